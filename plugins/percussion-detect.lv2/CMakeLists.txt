# percussion-detect.lv2: the complete loadable bundle lands in ${VDRUM_LV2_BUILD_DIR}/percussion-detect.lv2/
# (binary, TTLs generated from parameters.hpp, presets, model file); cmake --install copies it
# to ${VDRUM_LV2_INSTALL_DIR}.
pkg_check_modules(LV2 REQUIRED IMPORTED_TARGET lv2)

set(bundle_dir ${VDRUM_LV2_BUILD_DIR}/percussion-detect.lv2)
set(PERCUSSION_DETECT_BUNDLE_DIR ${bundle_dir} CACHE INTERNAL "The built percussion-detect bundle")

# The model files, those the engine has, ship inside the bundle under their own names: the
# live one, and the offline one (more look-ahead), which the plugin runs when its look-ahead is
# set to Render and vdrum-transcribe runs by default, and the one that gives Render's weak peaks
# (and vdrum-transcribe's song pass) a second opinion; and the metal namer and the note verifier,
# which hear 280 ms of each of Render's notes (and of vdrum-transcribe's song pass's). KIND is
# MODEL, OFFLINE_MODEL, CONFIRM_MODEL, METAL_NAMER or NOTE_VERIFIER; sets
# PERCUSSION_DETECT_<KIND>_FILE_NAME ("" without one).
set(model_output "")
function(vdrum_bundle_model kind file)
  set(name "")
  if(file)
    get_filename_component(name ${file} NAME)
    add_custom_command(OUTPUT ${bundle_dir}/${name}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${bundle_dir}
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${bundle_dir}/${name}
      DEPENDS ${file}
      COMMENT "Copying ${name} into percussion-detect.lv2")
    set(model_output ${model_output} ${bundle_dir}/${name} PARENT_SCOPE)
  endif()
  set(PERCUSSION_DETECT_${kind}_FILE_NAME "${name}" CACHE INTERNAL "A model's name inside the bundle")
endfunction()
vdrum_bundle_model(MODEL "${VDRUM_DETECTOR_MODEL}")
vdrum_bundle_model(OFFLINE_MODEL "${VDRUM_DETECTOR_OFFLINE_MODEL}")
vdrum_bundle_model(CONFIRM_MODEL "${VDRUM_DETECTOR_CONFIRM_MODEL}")
vdrum_bundle_model(METAL_NAMER "${VDRUM_METAL_NAMER}")
vdrum_bundle_model(NOTE_VERIFIER "${VDRUM_NOTE_VERIFIER}")
set(model_file_name "${PERCUSSION_DETECT_MODEL_FILE_NAME}")

add_library(percussion_detect MODULE percussion_detect.cpp)
target_link_libraries(percussion_detect PRIVATE vdrum::dsp PkgConfig::LV2)
target_compile_definitions(percussion_detect PRIVATE VDRUM_MODEL_FILE_NAME="${model_file_name}"
  VDRUM_RENDER_MODEL_FILE_NAME="${PERCUSSION_DETECT_OFFLINE_MODEL_FILE_NAME}"
  VDRUM_CONFIRM_MODEL_FILE_NAME="${PERCUSSION_DETECT_CONFIRM_MODEL_FILE_NAME}"
  VDRUM_METAL_NAMER_FILE_NAME="${PERCUSSION_DETECT_METAL_NAMER_FILE_NAME}"
  VDRUM_NOTE_VERIFIER_FILE_NAME="${PERCUSSION_DETECT_NOTE_VERIFIER_FILE_NAME}")
set_target_properties(percussion_detect PROPERTIES
  PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${bundle_dir}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_options(percussion_detect PRIVATE -Wl,--no-undefined)
vdrum_warnings(percussion_detect)

# The TTL generator is a build-time tool: it never ships.
add_executable(vdrum_generate_ttl ttl/generate_ttl.cpp)
target_link_libraries(vdrum_generate_ttl PRIVATE vdrum::dsp)
target_compile_definitions(vdrum_generate_ttl PRIVATE
  VDRUM_VERSION_MINOR=${PROJECT_VERSION_MINOR} VDRUM_VERSION_PATCH=${PROJECT_VERSION_PATCH})
set_target_properties(vdrum_generate_ttl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
vdrum_warnings(vdrum_generate_ttl)

set(ttl_files ${bundle_dir}/manifest.ttl ${bundle_dir}/percussion-detect.ttl ${bundle_dir}/presets.ttl)
add_custom_command(OUTPUT ${ttl_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${bundle_dir}
  COMMAND vdrum_generate_ttl ${bundle_dir} $<TARGET_FILE_NAME:percussion_detect>
  DEPENDS vdrum_generate_ttl
  COMMENT "Generating percussion-detect.lv2 Turtle from parameters.hpp")
add_custom_target(percussion_detect_bundle ALL DEPENDS ${ttl_files} ${model_output})
add_dependencies(percussion_detect percussion_detect_bundle)

set(install_dir ${VDRUM_LV2_INSTALL_DIR}/percussion-detect.lv2)
install(TARGETS percussion_detect LIBRARY DESTINATION ${install_dir})
install(FILES ${ttl_files} ${model_output} DESTINATION ${install_dir})
