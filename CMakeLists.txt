cmake_minimum_required(VERSION 3.25)
project(skipframe VERSION 0.1.0 LANGUAGES C CXX)

# Sources are globbed per layer (CONFIGURE_DEPENDS) so that adding a file to a folder never needs an
# edit here: every layer folder is one library, every tests/<layer>/ folder is one test binary.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

option(SKIPFRAME_WITH_TORCH "Build the agents, the trainer and the commands that need LibTorch" ON)

# An AddressSanitizer build (docs/architecture.md, "Sanitizer builds"): -DSKIPFRAME_SANITIZE=address
# instruments every target of this project; the Debian libraries stay as they are.
set(SKIPFRAME_SANITIZE "" CACHE STRING "Sanitizer to build with: address (empty: none)")
if(SKIPFRAME_SANITIZE)
  if(NOT SKIPFRAME_SANITIZE STREQUAL "address")
    message(FATAL_ERROR "SKIPFRAME_SANITIZE=${SKIPFRAME_SANITIZE} is not a sanitizer this build knows; "
                        "allowed: address (or empty for none)")
  endif()
  add_compile_options(-fsanitize=${SKIPFRAME_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SKIPFRAME_SANITIZE})
endif()

# Debian's mujocoConfig.cmake names qhull's include folder, which libmujoco-dev does not pull in;
# the library and its header are all we need.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(tomlplusplus REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

# OSMesa is linked directly and alone: MuJoCo's GL loader prefers EGL whenever libEGL is in the
# process, which breaks an OSMesa context (docs/architecture.md, "Rendering").
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

# The commit every binary (and every run's summary.json) names is written at build time, so a
# build after a new commit or an edit records it (cmake/write_git_commit.cmake).
set(SKIPFRAME_GIT_COMMIT_SOURCE ${CMAKE_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(skipframe_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${SKIPFRAME_GIT_COMMIT_SOURCE}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_git_commit.cmake
  BYPRODUCTS ${SKIPFRAME_GIT_COMMIT_SOURCE}
  COMMENT "Recording the source commit" VERBATIM)

# ---- core: config, seeding, logging, timing, errors (no torch) ----
file(GLOB SKIPFRAME_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/*.cpp)
add_library(skipframe_core STATIC ${SKIPFRAME_CORE_SOURCES} ${SKIPFRAME_GIT_COMMIT_SOURCE})
add_dependencies(skipframe_core skipframe_git_commit)
target_include_directories(skipframe_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(skipframe_core PUBLIC
  SKIPFRAME_VERSION="${PROJECT_VERSION}"
  SKIPFRAME_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(skipframe_core PUBLIC fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus PNG::PNG Threads::Threads)

# ---- envs: physics, renderer, tasks, action repeat (no torch) ----
file(GLOB_RECURSE SKIPFRAME_ENV_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/envs/*.cpp)
add_library(skipframe_envs STATIC ${SKIPFRAME_ENV_SOURCES})
target_include_directories(skipframe_envs PUBLIC ${MUJOCO_INCLUDE_DIR} ${OSMESA_INCLUDE_DIR})
target_compile_definitions(skipframe_envs PUBLIC SKIPFRAME_MODEL_DIR="${CMAKE_SOURCE_DIR}/envs/models")
target_link_libraries(skipframe_envs PUBLIC skipframe_core ${MUJOCO_LIBRARY} Eigen3::Eigen ${OSMESA_LIBRARY})

# ---- buffers: frame store, D1/D2 views, batch assembly (no torch) ----
file(GLOB SKIPFRAME_BUFFER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/buffers/*.cpp)
if(SKIPFRAME_BUFFER_SOURCES)
  add_library(skipframe_buffers STATIC ${SKIPFRAME_BUFFER_SOURCES})
  target_link_libraries(skipframe_buffers PUBLIC skipframe_core PkgConfig::ZSTD PkgConfig::LZ4)
else()
  add_library(skipframe_buffers INTERFACE)
  target_link_libraries(skipframe_buffers INTERFACE skipframe_core)
endif()

# ---- torch: networks, SAC, relabelers (agents/) and augmentations (augment/) ----
# <torch/torch.h> costs ~20 s per translation unit here, so it is precompiled once for this library
# (and reused by test_agents); headers outside agents/ and augment/ never include torch.
if(SKIPFRAME_WITH_TORCH)
  find_package(Torch REQUIRED)
  file(GLOB SKIPFRAME_TORCH_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_SOURCE_DIR}/agents/*.cpp ${CMAKE_SOURCE_DIR}/augment/*.cpp)
  add_library(skipframe_torch STATIC ${SKIPFRAME_TORCH_SOURCES})
  # oneDNN, which LibTorch links for its convolutions, also runs the linear layers' products
  # (agents/gemm_linear.h): found by its runtime name, as Debian's libtorch depends on it.
  find_library(DNNL_LIBRARY NAMES dnnl libdnnl.so.3 libdnnl.so.2 REQUIRED)
  target_link_libraries(skipframe_torch PUBLIC skipframe_envs skipframe_buffers ${TORCH_LIBRARIES} ${DNNL_LIBRARY})
  target_compile_definitions(skipframe_torch PUBLIC SKIPFRAME_WITH_TORCH=1)
  target_precompile_headers(skipframe_torch PRIVATE <torch/torch.h>)
  # The fused Adam pass vectorises its square root only without errno (sqrt of a negative never
  # happens there: its argument is a sum of squares); its own flags rule out the shared PCH.
  set_source_files_properties(${CMAKE_SOURCE_DIR}/agents/fused_adam.cpp PROPERTIES
    COMPILE_OPTIONS "-fno-math-errno" SKIP_PRECOMPILE_HEADERS ON)
  # Pulls agents/torch_allocator.cpp (LibTorch's CPU allocator, registered before main) into every
  # program that links this library, including those that call nothing in it.
  target_link_options(skipframe_torch INTERFACE "LINKER:-u,skipframe_torch_allocator_anchor")
endif()

# ---- trainer: the off-policy loop over the seams above (no torch: agents come in by interface) ----
file(GLOB SKIPFRAME_TRAINER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/trainer/*.cpp)
add_library(skipframe_trainer STATIC ${SKIPFRAME_TRAINER_SOURCES})
target_link_libraries(skipframe_trainer PUBLIC skipframe_envs skipframe_buffers)

# ---- the command-line program ----
# Everything but main() is a library, so that tests can drive runs without the program.
file(GLOB SKIPFRAME_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/experiments/*.cpp)
list(FILTER SKIPFRAME_CLI_SOURCES EXCLUDE REGEX "/main\\.cpp$")
add_library(skipframe_experiments STATIC ${SKIPFRAME_CLI_SOURCES})
target_link_libraries(skipframe_experiments PUBLIC skipframe_trainer skipframe_envs skipframe_buffers CLI11::CLI11)
if(SKIPFRAME_WITH_TORCH)
  target_link_libraries(skipframe_experiments PUBLIC skipframe_torch)
endif()
add_executable(skipframe ${CMAKE_SOURCE_DIR}/experiments/main.cpp)
target_link_libraries(skipframe PRIVATE skipframe_experiments)

# ---- tests: one GoogleTest binary per tests/<layer>/ folder ----
enable_testing()
include(GoogleTest)
file(GLOB SKIPFRAME_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*)
foreach(test_dir ${SKIPFRAME_TEST_DIRS})
  if(IS_DIRECTORY ${test_dir})
    get_filename_component(layer ${test_dir} NAME)
    file(GLOB layer_test_sources CONFIGURE_DEPENDS ${test_dir}/*.cpp)
    if((layer STREQUAL "agents" OR layer STREQUAL "training" OR layer STREQUAL "experiments") AND NOT SKIPFRAME_WITH_TORCH)
      set(layer_test_sources "")  # the agent tests need LibTorch
    endif()
    if(layer_test_sources)
      add_executable(test_${layer} ${layer_test_sources} ${CMAKE_SOURCE_DIR}/tests/test_main.cpp)
      target_link_libraries(test_${layer} PRIVATE skipframe_trainer skipframe_envs skipframe_buffers GTest::gtest)
      if(layer STREQUAL "training" OR layer STREQUAL "experiments")
        target_link_libraries(test_${layer} PRIVATE skipframe_experiments)
      endif()
      if(layer STREQUAL "agents" OR layer STREQUAL "training")
        target_link_libraries(test_${layer} PRIVATE skipframe_torch)
        target_precompile_headers(test_${layer} REUSE_FROM skipframe_torch)
      endif()
      target_include_directories(test_${layer} PRIVATE ${CMAKE_SOURCE_DIR})
      target_compile_definitions(test_${layer} PRIVATE SKIPFRAME_BINARY="$<TARGET_FILE:skipframe>")
      if(layer STREQUAL "cli")
        target_compile_definitions(test_${layer} PRIVATE SKIPFRAME_CMAKE_COMMAND="${CMAKE_COMMAND}")
      endif()
      if(layer STREQUAL "cli" OR layer STREQUAL "training")
        add_dependencies(test_${layer} skipframe)  # these tests run the program itself
      endif()
      gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
    endif()
  endif()
endforeach()
