set(OPENMSX_DIR /usr/share/games/openttd/baseset/openmsx CACHE PATH "Debian openttd-openmsx songs (real Standard MIDI Files)")
set(MIDO_REFERENCE_DIR ${CMAKE_BINARY_DIR}/test-data/mido)

vdrum_add_test(test_core
  SOURCES test_gm_drums.cpp test_smf_roundtrip.cpp test_smf_malformed.cpp test_onset_score.cpp
  LIBS vdrum::core)

# The reader against what another implementation (python3-mido) reads from real files.
# The expected values are computed at test time by the fixture below, not stored.
vdrum_add_test(test_smf_mido
  SOURCES test_smf_mido.cpp
  LIBS vdrum::core
  DEFINITIONS OPENMSX_DIR="${OPENMSX_DIR}" MIDO_REFERENCE_DIR="${MIDO_REFERENCE_DIR}")
add_test(NAME mido_reference
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mido_reference.py ${OPENMSX_DIR} ${MIDO_REFERENCE_DIR})
set_tests_properties(mido_reference PROPERTIES FIXTURES_SETUP mido_reference)
vdrum_tests_require(test_smf_mido mido_reference)
