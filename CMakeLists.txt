cmake_minimum_required(VERSION 3.20)
project(vkd LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMesh REQUIRED CONFIG)   # CGAL ships a broken FindOpenMesh: use the package's config
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
find_package(Catch2 2 REQUIRED)
find_library(MPFR_LIB mpfr REQUIRED)
find_library(GMP_LIB gmp REQUIRED)
find_library(GMPXX_LIB gmpxx REQUIRED)

# --- core library: no CGAL, no Embree in these sources -------------------------------------
add_library(vkd_core STATIC
  src/vkd/error.cpp
  src/vkd/exact_number.cpp
  src/vkd/scene_io.cpp
  src/vkd/case_io.cpp
  src/vkd/json_out.cpp
  src/vkd/atomic_file.cpp
  src/vkd/closed_form.cpp
  src/check/result_check.cpp
)
target_include_directories(vkd_core PUBLIC src)
target_link_libraries(vkd_core PUBLIC nlohmann_json::nlohmann_json ${GMPXX_LIB} ${MPFR_LIB} ${GMP_LIB}
                      PRIVATE OpenMeshCore)
target_compile_options(vkd_core PRIVATE -Wall -Wextra)

# --- exact reference: the only code that names a CGAL kernel -------------------------------
add_library(vkd_reference STATIC
  reference/vkd/exact_domains.cpp
)
target_include_directories(vkd_reference PUBLIC reference)
target_link_libraries(vkd_reference PUBLIC vkd_core PRIVATE CGAL::CGAL)
target_compile_definitions(vkd_reference PRIVATE CGAL_USE_GMPXX=1)

# --- fast estimators: Embree (src/fast/embree_scene.cpp only), no CGAL ------------------------
add_library(vkd_fast STATIC
  src/fast/embree_scene.cpp
  src/fast/surface_sampler.cpp
  src/fast/visibility_integrand.cpp
  src/fast/sample_table.cpp
  src/fast/estimator.cpp
  src/fast/mc.cpp
  src/fast/mc_stratified.cpp
  src/fast/mc_cv.cpp
  src/fast/occlusion_cull.cpp
  src/fast/estimate_json.cpp
)
target_include_directories(vkd_fast PUBLIC src)
target_link_libraries(vkd_fast PUBLIC vkd_core TBB::tbb PRIVATE embree)
target_compile_options(vkd_fast PRIVATE -Wall -Wextra)

# --- error against run time report (exact + fast) ------------------------------------------
add_library(vkd_report STATIC src/report/error_report.cpp)
target_link_libraries(vkd_report PUBLIC vkd_reference vkd_fast vkd_core)
target_compile_options(vkd_report PRIVATE -Wall -Wextra)

# --- command-line tool ---------------------------------------------------------------------
add_executable(vkd
  tools/vkd/main.cpp
  tools/vkd/cmd_factor.cpp
  # --- further subcommands: one line each
  tools/vkd/cmd_check.cpp
  tools/vkd/cmd_report.cpp
)
target_include_directories(vkd PRIVATE tools/vkd)
target_link_libraries(vkd PRIVATE vkd_report vkd_reference vkd_fast vkd_core CLI11::CLI11 TBB::tbb)
set_target_properties(vkd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(vkd PRIVATE VKD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# --- tests ---------------------------------------------------------------------------------
enable_testing()
add_executable(vkd_tests
  tests/src/polygon_integral_test.cpp
  tests/src/scene_io_test.cpp
  tests/src/exact_number_test.cpp
  tests/reference/exact_factor_test.cpp
  tests/reference/visibility_test.cpp
  tests/fast/estimator_test.cpp
  tests/check/result_check_test.cpp
)
target_link_libraries(vkd_tests PRIVATE vkd_reference vkd_fast vkd_core Catch2::Catch2WithMain)
target_compile_definitions(vkd_tests PRIVATE VKD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                              VKD_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
include(Catch)
catch_discover_tests(vkd_tests)
add_test(NAME cli_contract COMMAND ${CMAKE_SOURCE_DIR}/tests/tools/cli_test.sh $<TARGET_FILE:vkd> ${CMAKE_SOURCE_DIR})

# --- benchmarks (printed, not asserted): build/vkd_bench SOURCE_DIR [SHARED_DIR] ------------
add_executable(vkd_bench tools/bench/vkd_bench.cpp)
target_link_libraries(vkd_bench PRIVATE vkd_reference vkd_fast vkd_core TBB::tbb)
set_target_properties(vkd_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
