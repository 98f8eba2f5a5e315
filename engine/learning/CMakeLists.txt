# engine/learning: networks and their trainers (MLP + Adam, Gaussian policy + PPO,
# VAE, DDPG, GRU regressor), state dicts and TorchScript.
#
# libtorch's start-up costs ~0.6 s, so tb_learning does not link it: the torch code
# (torch_*.cc) is the module libtb_learning_torch.so, which tb_learning dlopens on the
# first use of a network (backend.cc, interface in torch_backend.h). Programs that use
# no network never load torch. With TB_WITH_TORCH=OFF there is no module and every
# network constructor throws UserError, so the rest of the project builds without torch.
set(TB_LEARNING_PURE_SOURCES  # no torch, needed on both sides of the module boundary
  exploration_noise.cc
  named_tensor.cc
  replay_buffer.cc
  specs.cc
)
add_library(tb_learning STATIC
  ${TB_LEARNING_PURE_SOURCES}
  backend.cc
  model_files.cc
  networks.cc
)
target_link_libraries(tb_learning PUBLIC tb_core)
target_link_libraries(tb_learning PRIVATE nlohmann_json::nlohmann_json)

if(TB_WITH_TORCH)
  find_package(Torch QUIET)
  if(NOT Torch_FOUND AND NOT TORCH_FOUND)
    message(FATAL_ERROR "TB_WITH_TORCH=ON but libtorch was not found: install libtorch-dev "
                        "(scripts/setup.sh) or configure with -DTB_WITH_TORCH=OFF")
  endif()
  # Self-contained: its own copies of the pure sources and of tb_core (built PIC),
  # only tb_learning_backend exported, no undefined symbol left for the executable.
  add_library(tb_learning_torch MODULE
    ${TB_LEARNING_PURE_SOURCES}
    torch_io.cc
    torch_module.cc
    torch_networks.cc
  )
  target_link_libraries(tb_learning_torch PRIVATE tb_core torch)
  set_target_properties(tb_learning_torch PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(tb_learning_torch PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)

  target_compile_definitions(tb_learning PRIVATE TB_LEARNING_TORCH_MODULE="$<TARGET_FILE:tb_learning_torch>")
  target_link_libraries(tb_learning PRIVATE ${CMAKE_DL_LIBS})
  # Whatever links tb_learning gets the module built too.
  add_dependencies(tb_learning tb_learning_torch)
endif()
