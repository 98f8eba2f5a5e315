# libFuzzer targets for the loaders (TB_BUILD_FUZZ=ON, clang only; the whole
# build is instrumented with -fsanitize=fuzzer-no-link,address,undefined).
# scripts/fuzz.sh builds them, generates the seed corpora and runs each.
function(tb_add_fuzzer name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
endfunction()

tb_add_fuzzer(fuzz_urdf urdf_fuzz.cc tb_model)
tb_add_fuzzer(fuzz_scene scene_fuzz.cc tb_scene)
tb_add_fuzzer(fuzz_script script_fuzz.cc tb_runner tb_workflows)
tb_add_fuzzer(fuzz_session session_fuzz.cc tb_bed_bathing)
tb_add_fuzzer(fuzz_dmp dmp_fuzz.cc tb_motion)
tb_add_fuzzer(fuzz_zones zones_fuzz.cc tb_bed_bathing)
tb_add_fuzzer(fuzz_csv csv_fuzz.cc tb_core)
tb_add_fuzzer(fuzz_meta meta_fuzz.cc tb_recording)
tb_add_fuzzer(fuzz_ntu_skeleton ntu_skeleton_fuzz.cc tb_skeleton)
tb_add_fuzzer(fuzz_joint_recording joint_recording_fuzz.cc tb_ami)
tb_add_fuzzer(fuzz_fourier fourier_fuzz.cc tb_motion)
tb_add_fuzzer(fuzz_fuzzy_rules fuzzy_rules_fuzz.cc tb_ami)

# writes the generated seeds (DMP files, sessions, meta.json) into a corpus folder
add_executable(tb_fuzz_seeds make_seeds.cc)
target_include_directories(tb_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tb_fuzz_seeds PRIVATE tb_motion tb_bed_bathing tb_recording)
target_compile_definitions(tb_fuzz_seeds PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
