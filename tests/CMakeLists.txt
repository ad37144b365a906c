# Catch2 v2 (Debian 'catch2'): one test executable per area; ctest runs each test case separately
# so failures are reported by name.
add_library(gp_catch_main STATIC catch_main.cpp)
target_link_libraries(gp_catch_main PUBLIC Catch2::Catch2)

include(Catch)
# ctest test names are CMake list items: a ';' in a Catch test name splits it, and the cut name
# matches no test case, which Catch reports as a pass. Refuse such names at configure time.
file(GLOB_RECURSE GP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${GP_TEST_SOURCES})
  file(STRINGS ${src} bad REGEX "TEST_CASE\\(\"[^\"]*\;")
  if(bad)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';' (ctest would split it and run nothing): ${bad}")
  endif()
endforeach()
function(gp_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE granupress_lib gp_catch_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  # -w NoTests: a name that matches no test case fails instead of passing; exit 77 is a skip
  # (tests/Skip.hpp), not a pass.
  catch_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} EXTRA_ARGS -w NoTests
                       PROPERTIES ENVIRONMENT "GRANUPRESS_BIN=$<TARGET_FILE:granupress>" SKIP_RETURN_CODE 77)
endfunction()

gp_test(test_contact models/test_contact_impact.cpp models/test_oblique_impact.cpp models/test_coulomb_cap.cpp models/test_chung_ooi.cpp models/test_thornton_plastic.cpp)
gp_test(test_bonds models/test_bonds.cpp models/test_bonded_contacts.cpp)
gp_test(test_reference models/test_reference_solutions.cpp)
# The tests that compare with the SUNDIALS CVODE reference (the only users of SUNDIALS).
target_link_libraries(test_contact PRIVATE gp_reference)
target_link_libraries(test_reference PRIVATE gp_reference)
gp_test(test_moisture models/test_moisture.cpp)
gp_test(test_core core/test_neighbor_list.cpp core/test_bed_physics.cpp core/test_walls_and_monitor.cpp core/test_clumps.cpp core/test_settle_friction.cpp)
gp_test(test_scenes scenes/test_scene_validation.cpp scenes/test_fuzz_regressions.cpp scenes/test_csv_inputs.cpp scenes/test_contact_options.cpp scenes/test_extra_series.cpp)
gp_test(test_porcelain scenes/test_porcelain_pressing.cpp)
gp_test(test_die_protocol scenes/test_die_unloading.cpp scenes/test_pore_water.cpp)
gp_test(test_confined scenes/test_confined_compression.cpp)
gp_test(test_crush scenes/test_granule_crush.cpp)
gp_test(test_shear scenes/test_direct_shear.cpp)
gp_test(test_silo scenes/test_silo_discharge.cpp)
gp_test(test_sweep core/test_sweep.cpp)
gp_test(test_accuracy core/test_accuracy_rules.cpp)
gp_test(test_checkpoint core/test_checkpoint.cpp)
gp_test(test_include core/test_json_include.cpp)
gp_test(test_fit core/test_fit_law.cpp core/test_calibration.cpp)
gp_test(test_generators generators/test_granule_packing.cpp generators/test_bond_generator.cpp generators/test_granule_template.cpp
  generators/test_granule_placement.cpp generators/test_represented_porosity.cpp)

# The plotting script (core/analysis/plot.py, driven by `granupress plot`): figures of a run and of a sweep.
add_test(NAME "Plot script writes the figures of a run and of a sweep, refuses bad files, and is installed beside the binary"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core/test_plot.sh ${CMAKE_SOURCE_DIR}/core/analysis/plot.py)
set_tests_properties("Plot script writes the figures of a run and of a sweep, refuses bad files, and is installed beside the binary"
                     PROPERTIES ENVIRONMENT "GRANUPRESS_BIN=$<TARGET_FILE:granupress>" SKIP_RETURN_CODE 77)
# SIGTERM / SIGINT write a checkpoint and resume to identical results; kill -9 leaves readable files.
add_test(NAME "Signals stop a run, or a sweep's runs, with a checkpoint that resumes to identical results; kill -9 leaves readable results"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core/test_interrupt.sh $<TARGET_FILE:granupress>)
# results.h5 (SWMR), series.csv and snapshots.xdmf read while the run appends to them.
add_test(NAME "A run's results, series and snapshots can be read while it writes them, and only grow"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core/test_live_results.sh $<TARGET_FILE:granupress>)
# Two identical runs write identical files (outside /run_info); results.h5 records the settings used.
add_test(NAME "Identical runs write identical files; results record the scene, version and the settings used"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core/test_determinism.sh $<TARGET_FILE:granupress>)
# The scripts exit 77 when the Python lacks h5py, numpy or matplotlib: reported as skipped.
set_tests_properties("Signals stop a run, or a sweep's runs, with a checkpoint that resumes to identical results; kill -9 leaves readable results"
                     "Identical runs write identical files; results record the scene, version and the settings used"
                     "A run's results, series and snapshots can be read while it writes them, and only grow"
                     PROPERTIES SKIP_RETURN_CODE 77)
# snapshots.xdmf in ParaView (pvpython): every time step's particles, bonds and arrays against the HDF5
# files and the run, in all three XDMF readers; `granupress render` draws PNGs offscreen. Exit 77
# (skipped) without pvpython (Debian 'paraview'; .ci/run installs it with 'xvfb').
add_test(NAME "ParaView reads every snapshot's particles, bonds and arrays from snapshots.xdmf; render draws PNGs"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core/test_xdmf_paraview.sh $<TARGET_FILE:granupress>)
set_tests_properties("ParaView reads every snapshot's particles, bonds and arrays from snapshots.xdmf; render draws PNGs"
                     PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "OMP_NUM_THREADS=1")
# The layer rule (ARCHITECTURE.md, "Layers"): no source under core/, models/, generators/ or scenes/
# includes a layer above its own.
add_test(NAME "Layers: no source in core/, models/, generators/ or scenes/ includes a layer above its own"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_SOURCE_DIR})
add_subdirectory(dyssol)
