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
tb_add_fuzzer(fuzz_instructor instructor_fuzz.cc tb_ami)
tb_add_fuzzer(fuzz_ami_gru ami_gru_fuzz.cc tb_ami)
tb_add_fuzzer(fuzz_subjects subjects_fuzz.cc tb_ami)
tb_add_fuzzer(fuzz_wipe_pairs wipe_pairs_fuzz.cc tb_bed_bathing)
tb_add_fuzzer(fuzz_model_spec model_spec_fuzz.cc tb_learning)
tb_add_fuzzer(fuzz_teach_journal teach_journal_fuzz.cc tb_teachme)
tb_add_fuzzer(fuzz_teach_session teach_session_fuzz.cc tb_teachme)
tb_add_fuzzer(fuzz_teachme_manifest teachme_manifest_fuzz.cc tb_teachme)
tb_add_fuzzer(fuzz_taught_csv taught_csv_fuzz.cc tb_teachme)
tb_add_fuzzer(fuzz_pose_library pose_library_fuzz.cc tb_model)
tb_add_fuzzer(fuzz_nao_pose nao_pose_fuzz.cc tb_skeleton)
tb_add_fuzzer(fuzz_mesh mesh_fuzz.cc tb_model)
tb_add_fuzzer(fuzz_mesh_dae mesh_fuzz.cc tb_model)  # Collada only; not in scripts/fuzz.sh's default list
target_compile_definitions(fuzz_mesh_dae PRIVATE TB_MESH_FUZZ_DAE=1)
tb_add_fuzzer(fuzz_recording recording_fuzz.cc tb_recording)
tb_add_fuzzer(fuzz_inspect_q inspect_q_fuzz.cc tb_model)
tb_add_fuzzer(fuzz_torch_zip torch_zip_fuzz.cc tb_core)

# writes the generated seeds (DMP files, sessions, meta.json, network specs,
# teaching journals and manifests, taught CSVs, pose libraries, NAO poses,
# meshes, recordings, inspect --q texts) into a corpus folder
add_executable(tb_fuzz_seeds make_seeds.cc)
target_include_directories(tb_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tb_fuzz_seeds PRIVATE tb_motion tb_bed_bathing tb_recording tb_learning tb_teachme tb_model)
target_compile_definitions(tb_fuzz_seeds PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
