# engine/learning: networks and their trainers (MLP + Adam, Gaussian policy + PPO,
# VAE, DDPG, GRU regressor), state dicts and TorchScript. libtorch is linked PRIVATE
# and appears only in torch_*.cc; with TB_WITH_TORCH=OFF torch_stub.cc stands in and
# every network throws UserError, so the rest of the project builds without torch.
set(TB_LEARNING_SOURCES
  backend.cc
  exploration_noise.cc
  model_files.cc
  named_tensor.cc
  replay_buffer.cc
  specs.cc
)
if(TB_WITH_TORCH)
  find_package(Torch QUIET)
  if(NOT Torch_FOUND AND NOT TORCH_FOUND)
    message(FATAL_ERROR "TB_WITH_TORCH=ON but libtorch was not found: install libtorch-dev "
                        "(scripts/setup.sh) or configure with -DTB_WITH_TORCH=OFF")
  endif()
  add_library(tb_learning STATIC ${TB_LEARNING_SOURCES} torch_io.cc torch_networks.cc)
  target_link_libraries(tb_learning PRIVATE torch)
else()
  add_library(tb_learning STATIC ${TB_LEARNING_SOURCES} torch_stub.cc)
endif()
target_link_libraries(tb_learning PUBLIC tb_core)
target_link_libraries(tb_learning PRIVATE nlohmann_json::nlohmann_json)
