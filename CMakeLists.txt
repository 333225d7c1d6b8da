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
find_package(OpenSSL REQUIRED COMPONENTS Crypto)   # SHA-256 of case digests (vkd/case_digest.h)
find_package(CGAL REQUIRED)
find_package(Catch2 2 REQUIRED)
find_library(MPFR_LIB mpfr REQUIRED)
find_library(GMP_LIB gmp REQUIRED)
find_library(GMPXX_LIB gmpxx REQUIRED)
# VTK: ParaView's bundled VTK 9.2 (Debian's paraview-dev; libvtk9-dev conflicts with python3-paraview)
if(NOT VTK_DIR AND EXISTS /usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk)
  set(VTK_DIR /usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk CACHE PATH "VTK config folder")
endif()
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

# The project's warnings, on every target (vkd_warnings() at the end of this file); -Werror
# with -DVKD_WERROR=ON (tools/test --full and .ci/run).
option(VKD_WERROR "turn the project's warnings into errors" OFF)
function(vkd_warnings)
  foreach(t ${ARGN})
    target_compile_options(${t} PRIVATE -Wall -Wextra $<$<BOOL:${VKD_WERROR}>:-Werror>)
  endforeach()
endfunction()

# The executables' allocator: jemalloc (Debian's libjemalloc-dev). The exact engine makes and
# frees many small objects (CGAL's sweep and lazy numbers, GMP's integers): 9-11% faster on the
# Sponza pixel and centroid sets than with glibc's malloc (README). Off by default when
# CMAKE_CXX_FLAGS asks for a sanitizer (tools/sanitize, tools/fuzz), which brings its own.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(vkd_jemalloc_default OFF)
else()
  set(vkd_jemalloc_default ON)
endif()
option(VKD_JEMALLOC "link the executables with jemalloc" ${vkd_jemalloc_default})
if(VKD_JEMALLOC)
  find_library(VKD_JEMALLOC_LIBRARY NAMES jemalloc)
  if(NOT VKD_JEMALLOC_LIBRARY)
    message(FATAL_ERROR "jemalloc not found (Debian's libjemalloc-dev): run tools/setup, or configure with -DVKD_JEMALLOC=OFF")
  endif()
endif()
function(vkd_allocator)
  if(VKD_JEMALLOC)
    foreach(t ${ARGN})
      target_link_libraries(${t} PRIVATE ${VKD_JEMALLOC_LIBRARY})
    endforeach()
  endif()
endfunction()

# Every library is one folder and is named after it: vkd_library(FOLDER SOURCES f.cpp...
# [PUBLIC deps...] [PRIVATE deps...]) makes the static library vkd_<name> of FOLDER's sources
# (given relative to FOLDER), with the project's warnings, where <name> is the folder under src/
# (src/fast -> vkd_fast), "reference" for reference/vkd, and "core" for src/vkd (the executable
# built from tools/vkd is vkd). src/ is on every library's public include path; reference/ only
# on vkd_reference's, the one library that names a CGAL kernel.
function(vkd_library folder)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  if(folder STREQUAL "src/vkd")
    set(name vkd_core)
  elseif(folder STREQUAL "reference/vkd")
    set(name vkd_reference)
  else()
    string(REGEX REPLACE "^src/" "" leaf "${folder}")
    set(name vkd_${leaf})
  endif()
  list(TRANSFORM L_SOURCES PREPEND "${folder}/")
  add_library(${name} STATIC ${L_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
  if(folder STREQUAL "reference/vkd")
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/reference)
  endif()
  target_link_libraries(${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  vkd_warnings(${name})
endfunction()

# --- core: types, scene and case I/O, closed form, JSON (no CGAL, no Embree) ---------------
vkd_library(src/vkd SOURCES
  error.cpp exact_number.cpp scene_io.cpp mesh_check.cpp json_lines.cpp case_io.cpp case_digest.cpp
  shard.cpp json_out.cpp atomic_file.cpp closed_form.cpp closed_form_fast.cpp photon_io.cpp photon_map.cpp
  PUBLIC nlohmann_json::nlohmann_json ${GMPXX_LIB} ${MPFR_LIB} ${GMP_LIB}
  PRIVATE OpenMeshCore OpenSSL::Crypto)

# --- exact reference: the only code that names a CGAL kernel -------------------------------
vkd_library(reference/vkd SOURCES exact_domains.cpp exact_receivers.cpp receiver_shadows.cpp receiver_split.cpp
  exact_cells.cpp cover_guess.cpp cover_check.cpp winding_arrangement.cpp
  PUBLIC vkd_core PRIVATE CGAL::CGAL TBB::tbb)
target_compile_definitions(vkd_reference PRIVATE CGAL_USE_GMPXX=1)

# --- fast estimators: Embree (src/fast/embree_scene.cpp only), no CGAL ------------------------
vkd_library(src/fast SOURCES
  embree_scene.cpp surface_sampler.cpp visibility_integrand.cpp sample_table.cpp estimator.cpp mc.cpp
  mc_stratified.cpp mc_cv.cpp shadow_regions.cpp triangle_bvh.cpp estimate_json.cpp float_split.cpp
  PUBLIC vkd_core TBB::tbb PRIVATE embree)

# --- density estimation: exact visibility; factors exact or Monte Carlo (a Normalizer) -------
vkd_library(src/estimate SOURCES density_estimate.cpp mc_normalizer.cpp
  PUBLIC vkd_reference vkd_fast vkd_core)

# --- VTK output: the only code that includes VTK (never together with CGAL) -----------------
vkd_library(src/io SOURCES vtk_domains.cpp
  PUBLIC vkd_core PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

# --- vkd check: judging other renderers' factors, golden references --------------------------
vkd_library(src/check SOURCES result_check.cpp golden_reference.cpp PUBLIC vkd_core)

# --- error against run time report (exact + fast) ------------------------------------------
vkd_library(src/report SOURCES error_report.cpp PUBLIC vkd_reference vkd_fast vkd_core)

# --- rendering: photon tracing, stages per pixel, reference images (no CGAL header here) -----
find_package(PNG REQUIRED)   # Debian libpng-dev: the PNG writer (src/render/image_io.cpp)
vkd_library(src/render SOURCES
  render_case.cpp light_sampler.cpp photon_tracer.cpp image_io.cpp reference_image.cpp stage_skips.cpp
  renderer.cpp
  PUBLIC vkd_estimate vkd_fast vkd_core TBB::tbb PRIVATE PNG::PNG)

# --- stability report on stiff cases (exact + closed-form + fast) ----------------------------
vkd_library(src/stability SOURCES stability.cpp PUBLIC vkd_reference vkd_fast vkd_core)

# --- command-line tool ---------------------------------------------------------------------
add_executable(vkd
  tools/vkd/main.cpp
  tools/vkd/cmd_factor.cpp
  tools/vkd/cmd_merge.cpp
  tools/vkd/cmd_estimate.cpp
  tools/vkd/cmd_domains.cpp
  # --- further subcommands: one line each
  tools/vkd/cmd_check.cpp
  tools/vkd/cmd_report.cpp
  tools/vkd/cmd_render.cpp
  tools/vkd/cmd_stability.cpp
)
target_include_directories(vkd PRIVATE tools/vkd)
target_link_libraries(vkd PRIVATE vkd_render vkd_estimate vkd_report vkd_stability vkd_check vkd_reference vkd_io vkd_fast vkd_core
                      CLI11::CLI11 TBB::tbb)
set_target_properties(vkd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
vkd_allocator(vkd)
target_compile_definitions(vkd PRIVATE VKD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# --- tests ---------------------------------------------------------------------------------
enable_testing()
add_executable(vkd_tests
  tests/src/polygon_integral_test.cpp
  tests/src/plane_frame_test.cpp
  tests/src/closed_form_fast_test.cpp
  tests/src/scene_io_test.cpp
  tests/src/case_digest_test.cpp
  tests/src/shard_test.cpp
  tests/src/exact_number_test.cpp
  tests/src/split_visibility_test.cpp
  tests/reference/exact_factor_test.cpp
  tests/reference/visibility_test.cpp
  tests/reference/shared_scenes_test.cpp
  tests/estimate/density_estimate_test.cpp
  tests/reference/exact_cells_test.cpp
  tests/reference/exact_stats_test.cpp
  tests/reference/filtered_exact_test.cpp
  tests/reference/cover_guess_test.cpp
  tests/reference/cover_check_test.cpp
  tests/reference/winding_arrangement_test.cpp
  tests/reference/line_plane_test.cpp
  tests/reference/exact_frame_test.cpp
  tests/reference/candidate_traversal_test.cpp
  tests/reference/labelled_clip_test.cpp
  tests/src/io/vtk_domains_test.cpp
  tests/fast/estimator_test.cpp
  tests/fast/shadow_regions_test.cpp
  tests/fast/float_split_test.cpp
  tests/fast/triangle_bvh_test.cpp
  tests/check/result_check_test.cpp
  tests/render/photon_tracer_test.cpp
  tests/render/render_case_test.cpp
  tests/render/reference_image_test.cpp
  tests/render/corner_estimate_test.cpp
  tests/render/image_io_test.cpp
  tests/estimate/mc_normalizer_test.cpp
  tests/stiff/stiff_cases_test.cpp
  tests/src/double_double_test.cpp
  tests/src/dd_interval_test.cpp
  tests/reference/exact_piece_test.cpp
  tests/src/mesh_check_test.cpp
  tests/src/json_lines_test.cpp
  tests/report/error_report_test.cpp
)
target_link_libraries(vkd_tests PRIVATE vkd_render vkd_estimate vkd_report vkd_check vkd_reference vkd_io vkd_fast vkd_core Catch2::Catch2WithMain
                      VTK::CommonCore VTK::CommonDataModel VTK::IOXML PNG::PNG)
target_compile_definitions(vkd_tests PRIVATE VKD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                              VKD_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
include(Catch)
catch_discover_tests(vkd_tests TEST_SPEC "~[shared]")
# The shared scenes (Cornell box, Sponza): skipped with the reason when ../shared is absent.
set(VKD_SHARED "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "shared data folder (scenes/)")
foreach(scene cornell sponza)
  add_test(NAME shared_${scene} COMMAND ${CMAKE_SOURCE_DIR}/tests/tools/run_if_shared.sh ${VKD_SHARED}
           $<TARGET_FILE:vkd_tests> "[${scene}]")
  set_tests_properties(shared_${scene} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200)
endforeach()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli_factor COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/tools/cli_test.py $<TARGET_FILE:vkd>)
add_test(NAME golden_check_cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/tools/golden_check_test.py $<TARGET_FILE:vkd> ${CMAKE_SOURCE_DIR})
add_test(NAME shard_merge_cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/tools/shard_merge_test.py $<TARGET_FILE:vkd> ${CMAKE_SOURCE_DIR})
add_test(NAME estimators_cli COMMAND ${CMAKE_SOURCE_DIR}/tests/tools/estimators_cli_test.sh $<TARGET_FILE:vkd> ${CMAKE_SOURCE_DIR})
add_test(NAME report_cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/tools/report_cli_test.py $<TARGET_FILE:vkd> ${CMAKE_SOURCE_DIR})
add_test(NAME domains_cli COMMAND ${CMAKE_SOURCE_DIR}/tests/tools/domains_cli_test.sh $<TARGET_FILE:vkd> ${CMAKE_SOURCE_DIR})
# --shard over a private single-node Slurm (tools/slurm); exit 77 = skipped with the reason (not under VKD_REQUIRE_SLURM=1)
add_test(NAME slurm_shards COMMAND ${CMAKE_SOURCE_DIR}/tests/tools/slurm_test.sh $<TARGET_FILE:vkd> ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm_shards PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 300)
# ParaView checks of `vkd domains` (pvpython, headless under an Xvfb each test starts with -displayfd); exit 77 = skipped with the reason
foreach(mode integrals screenshot)
  add_test(NAME paraview_domains_${mode}
           COMMAND ${CMAKE_SOURCE_DIR}/tests/tools/paraview_domains_test.py ${mode} $<TARGET_FILE:vkd> ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/paraview_domains_${mode})
  set_tests_properties(paraview_domains_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()

# --- benchmarks (printed, not asserted): build/vkd_bench SOURCE_DIR [SHARED_DIR] ------------
add_executable(vkd_bench tools/bench/vkd_bench.cpp)
target_link_libraries(vkd_bench PRIVATE vkd_reference vkd_fast vkd_core TBB::tbb)
set_target_properties(vkd_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
vkd_allocator(vkd_bench)

# vkd render: small renders against independent references (closed form, path tracer)
foreach(mode leak analytic auto threads errors estimate seeds)
  add_test(NAME render_${mode}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/tools/render_cli_test.py ${mode} $<TARGET_FILE:vkd>
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/render_${mode})
  set_tests_properties(render_${mode} PROPERTIES TIMEOUT 300)
endforeach()

# --- stiff cases, fuzzing, sanitizers (issue 6) ---------------------------------------------
# libFuzzer targets: configure a separate tree with clang (tools/fuzz does it), never the main one.
option(VKD_FUZZ "build the libFuzzer targets (needs clang; see tools/fuzz)" OFF)
if(VKD_FUZZ)
  foreach(t case_json obj exact mesh)
    add_executable(fuzz_${t} tests/fuzz/fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE vkd_reference vkd_core)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    vkd_warnings(fuzz_${t})
  endforeach()
endif()
add_test(NAME stiff_cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/tools/stiff_cli_test.py $<TARGET_FILE:vkd> ${CMAKE_SOURCE_DIR})
set_tests_properties(stiff_cli PROPERTIES TIMEOUT 900)

# OpenMesh 9's property vectors, instantiated in the mesh reader, trip GCC 12's
# -Wmaybe-uninitialized inside <bits/new_allocator.h> (a false positive in library code).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")   # clang (the fuzz tree) has no such warning
  set_source_files_properties(src/vkd/scene_io.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
vkd_warnings(vkd vkd_tests vkd_bench)  # the libraries get them from vkd_library()
