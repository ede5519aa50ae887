find_program(OSCSEND oscsend REQUIRED)  # liblo-tools: a real OSC sender that is not ours

vdrum_add_test(test_osc
  SOURCES test_osc_decode.cpp test_osc_receiver.cpp
  LIBS vdrum::osc
  DEFINITIONS OSCSEND="${OSCSEND}")
