cmake_minimum_required(VERSION 3.25)
project(skipframe VERSION 0.1.0 LANGUAGES C CXX)

# One folder is one library (docs/architecture.md, "Layers", has the table this file follows):
# sources are globbed per folder (CONFIGURE_DEPENDS), so adding a file to a folder needs no edit
# here; every tests/<layer>/ folder is one test binary. A library links only the layers below it.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitizer builds (docs/architecture.md, "Sanitizer builds"): -DSKIPFRAME_SANITIZE=address or
# address,undefined instruments every target of this project; the Debian libraries stay as they are.
set(SKIPFRAME_SANITIZE "" CACHE STRING "Sanitizers to build with: address, undefined or address,undefined (empty: none)")
if(SKIPFRAME_SANITIZE)
  if(NOT SKIPFRAME_SANITIZE MATCHES "^(address|undefined|address,undefined|undefined,address)$")
    message(FATAL_ERROR "SKIPFRAME_SANITIZE=${SKIPFRAME_SANITIZE} is not a sanitizer set this build knows; "
                        "allowed: address, undefined, address,undefined (or empty for none)")
  endif()
  add_compile_options(-fsanitize=${SKIPFRAME_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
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

# skipframe_layer(NAME FOLDER [REGISTERS] [TORCH] DEPENDS lib...): the library of one folder.
# REGISTERS: its files register agents, relabelers, augmentations or tasks from static
# initialisers, so every program links it whole (skipframe_link_registered below); otherwise the
# linker would drop a file nothing names, and its registration with it.
# TORCH: it includes LibTorch, whose header is precompiled once (skipframe_nn's) and reused.
set(SKIPFRAME_REGISTERING_LIBRARIES "")
function(skipframe_layer name folder)
  cmake_parse_arguments(LAYER "REGISTERS;TORCH" "" "DEPENDS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "/main\\.cpp$")
  if(sources)
    add_library(${name} STATIC ${sources})
    target_link_libraries(${name} PUBLIC ${LAYER_DEPENDS})
    if(LAYER_TORCH AND NOT name STREQUAL "skipframe_nn")
      target_precompile_headers(${name} REUSE_FROM skipframe_nn)
    endif()
  else()
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE ${LAYER_DEPENDS})
  endif()
  define_property(TARGET PROPERTY SKIPFRAME_TORCH)
  set_property(TARGET ${name} PROPERTY SKIPFRAME_TORCH ${LAYER_TORCH})
  if(LAYER_REGISTERS AND sources)
    set(SKIPFRAME_REGISTERING_LIBRARIES ${SKIPFRAME_REGISTERING_LIBRARIES} ${name} PARENT_SCOPE)
  endif()
endfunction()

# ---- core/util: settings, errors, files, logs, timing, process set-up (no torch) ----
skipframe_layer(skipframe_util core/util)
target_sources(skipframe_util PRIVATE ${SKIPFRAME_GIT_COMMIT_SOURCE})
add_dependencies(skipframe_util skipframe_git_commit)
target_include_directories(skipframe_util PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(skipframe_util PUBLIC
  SKIPFRAME_VERSION="${PROJECT_VERSION}"
  SKIPFRAME_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(skipframe_util PUBLIC fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus PNG::PNG Threads::Threads)

# ---- envs: the Env seam, physics, renderer, ActionRepeat; envs/tasks: the tasks (no torch) ----
skipframe_layer(skipframe_envs envs DEPENDS skipframe_util ${MUJOCO_LIBRARY} Eigen3::Eigen ${OSMESA_LIBRARY})
target_include_directories(skipframe_envs PUBLIC ${MUJOCO_INCLUDE_DIR} ${OSMESA_INCLUDE_DIR})
target_compile_definitions(skipframe_envs PUBLIC SKIPFRAME_MODEL_DIR="${CMAKE_SOURCE_DIR}/envs/models")
skipframe_layer(skipframe_tasks envs/tasks REGISTERS DEPENDS skipframe_envs)

# ---- buffers: frame store, D1/D2 views, batch assembly (no torch) ----
skipframe_layer(skipframe_buffers buffers DEPENDS skipframe_envs PkgConfig::ZSTD PkgConfig::LZ4)

# ---- agents/api: the Agent and Relabeler seams, methods and the registries (no torch) ----
skipframe_layer(skipframe_agent_api agents/api DEPENDS skipframe_buffers)

# ---- agents/relabelers: none, average, idm, oracle (no torch: they reach models through the seams) ----
skipframe_layer(skipframe_relabelers agents/relabelers REGISTERS DEPENDS skipframe_agent_api)

# ---- core/trainer: the off-policy loop over the seams above (no torch: agents come in by interface) ----
skipframe_layer(skipframe_trainer core/trainer DEPENDS skipframe_agent_api skipframe_buffers skipframe_envs)

# ---- torch: agents/nn (networks, optimizers, runtime), augment/, agents/sac, agents/drq ----
# <torch/torch.h> costs ~20 s per translation unit here, so it is precompiled once (skipframe_nn)
# and reused by every torch library and test; headers outside these folders never include torch.
find_package(Torch REQUIRED)
# oneDNN, which LibTorch links for its convolutions, also runs the linear layers' products
# (agents/nn/gemm_linear.h): found by its runtime name, as Debian's libtorch depends on it.
find_library(DNNL_LIBRARY NAMES dnnl libdnnl.so.3 libdnnl.so.2 REQUIRED)
skipframe_layer(skipframe_nn agents/nn TORCH DEPENDS skipframe_agent_api ${TORCH_LIBRARIES} ${DNNL_LIBRARY})
target_precompile_headers(skipframe_nn PRIVATE <torch/torch.h>)
# The fused Adam pass vectorises its square root only without errno (sqrt of a negative never
# happens there: its argument is a sum of squares); its own flags rule out the shared PCH.
set_source_files_properties(${CMAKE_SOURCE_DIR}/agents/nn/fused_adam.cpp PROPERTIES
    COMPILE_OPTIONS "-fno-math-errno" SKIP_PRECOMPILE_HEADERS ON)
# Pulls agents/nn/torch_allocator.cpp (LibTorch's CPU allocator, registered before main) into
# every program that links this library, including those that call nothing in it.
target_link_options(skipframe_nn INTERFACE "LINKER:-u,skipframe_torch_allocator_anchor")
skipframe_layer(skipframe_augment augment REGISTERS TORCH DEPENDS skipframe_nn)
skipframe_layer(skipframe_sac agents/sac REGISTERS TORCH DEPENDS skipframe_nn skipframe_augment)
skipframe_layer(skipframe_drq agents/drq REGISTERS TORCH DEPENDS skipframe_sac)

# ---- experiments: run, report, sweep, bench, cli (the program) ----
skipframe_layer(skipframe_run experiments/run DEPENDS skipframe_trainer skipframe_agent_api skipframe_augment)
skipframe_layer(skipframe_report experiments/report DEPENDS skipframe_trainer)
skipframe_layer(skipframe_sweep experiments/sweep DEPENDS skipframe_run skipframe_report)
skipframe_layer(skipframe_bench experiments/bench DEPENDS skipframe_sweep skipframe_sac)
skipframe_layer(skipframe_cli experiments/cli DEPENDS skipframe_bench skipframe_sweep skipframe_report skipframe_run
  CLI11::CLI11)

# Every program links the registering libraries whole, so each registration in them holds:
# skipframe_link_registered(TARGET [TORCH]) (TORCH: also the agents and augmentations). The
# archives go first on the link line inside --whole-archive; their later, ordinary appearances
# (as other libraries' dependencies) then add nothing twice.
function(skipframe_link_registered target)
  cmake_parse_arguments(LINK "TORCH" "" "" ${ARGN})
  set(libraries "")
  foreach(library ${SKIPFRAME_REGISTERING_LIBRARIES})
    get_target_property(torch_library ${library} SKIPFRAME_TORCH)
    if(LINK_TORCH OR NOT torch_library)
      list(APPEND libraries ${library})
    endif()
  endforeach()
  target_link_libraries(${target} PRIVATE ${libraries})
  set(flags "LINKER:--whole-archive")
  foreach(library ${libraries})
    list(APPEND flags "$<TARGET_FILE:${library}>")
  endforeach()
  list(APPEND flags "LINKER:--no-whole-archive")
  target_link_options(${target} PRIVATE ${flags})
endfunction()

add_executable(skipframe ${CMAKE_SOURCE_DIR}/experiments/cli/main.cpp)
target_link_libraries(skipframe PRIVATE skipframe_cli)
skipframe_link_registered(skipframe TORCH)

# ---- tests: one GoogleTest binary per tests/<layer>/ folder ----
enable_testing()
# The write-failure injector the fault tests load with LD_PRELOAD (tests/support/write_failure_shim.c).
enable_language(C)
add_library(skipframe_write_failure_shim SHARED ${CMAKE_SOURCE_DIR}/tests/support/write_failure_shim.c)
include(GoogleTest)
file(GLOB SKIPFRAME_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*)
foreach(test_dir ${SKIPFRAME_TEST_DIRS})
  if(IS_DIRECTORY ${test_dir})
    get_filename_component(layer ${test_dir} NAME)
    file(GLOB layer_test_sources CONFIGURE_DEPENDS ${test_dir}/*.cpp)
    set(torch_layer OFF)
    if(layer STREQUAL "agents" OR layer STREQUAL "training" OR layer STREQUAL "experiments")
      set(torch_layer ON)
    endif()
    if(layer_test_sources)
      add_executable(test_${layer} ${layer_test_sources} ${CMAKE_SOURCE_DIR}/tests/test_main.cpp)
      target_link_libraries(test_${layer} PRIVATE skipframe_trainer skipframe_envs skipframe_buffers GTest::gtest)
      if(layer STREQUAL "training" OR layer STREQUAL "experiments" OR layer STREQUAL "cli")
        target_link_libraries(test_${layer} PRIVATE skipframe_cli)
      endif()
      if(torch_layer)
        target_link_libraries(test_${layer} PRIVATE skipframe_drq skipframe_sac skipframe_bench)
        target_precompile_headers(test_${layer} REUSE_FROM skipframe_nn)
      endif()
      if(torch_layer OR layer STREQUAL "cli")
        skipframe_link_registered(test_${layer} TORCH)
      else()
        skipframe_link_registered(test_${layer})
      endif()
      target_include_directories(test_${layer} PRIVATE ${CMAKE_SOURCE_DIR})
      target_compile_definitions(test_${layer} PRIVATE SKIPFRAME_BINARY="$<TARGET_FILE:skipframe>")
      if(layer STREQUAL "cli")
        target_compile_definitions(test_${layer} PRIVATE SKIPFRAME_CMAKE_COMMAND="${CMAKE_COMMAND}")
      endif()
      if(layer STREQUAL "cli" OR layer STREQUAL "training")
        add_dependencies(test_${layer} skipframe skipframe_write_failure_shim)  # these tests run the program itself
        target_compile_definitions(test_${layer} PRIVATE
          SKIPFRAME_WRITE_FAILURE_SHIM="$<TARGET_FILE:skipframe_write_failure_shim>")
      endif()
      gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
    endif()
  endif()
endforeach()
