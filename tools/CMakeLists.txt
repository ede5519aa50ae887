# Tools that belong to neither half: they move MIDI around.
add_subdirectory(bridge)
