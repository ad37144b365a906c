# The surrogate export (always) and the Dyssol pressing unit end to end through DyssolC (only when
# Dyssol is installed and the unit was built, models/dyssol/CMakeLists.txt).

# export-surrogate on generated sweep files; compiles the exported C header with the C compiler.
gp_test(test_surrogate test_surrogate.cpp)
target_compile_definitions(test_surrogate PRIVATE GP_C_COMPILER="${CMAKE_C_COMPILER}")

find_program(DYSSOLC_EXECUTABLE DyssolC)
find_file(DYSSOL_MATERIALS_DB Materials.dmdb PATHS /usr/share/Dyssol/MaterialsDB /usr/local/share/Dyssol/MaterialsDB)
find_file(DYSSOL_INLET_UNIT libInlet.so PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/Dyssol/Units /usr/lib/Dyssol/Units
          /usr/local/lib/Dyssol/Units)
if(NOT GRANUPRESS_DYSSOL_UNIT_DIR OR NOT DYSSOLC_EXECUTABLE OR NOT DYSSOL_MATERIALS_DB OR NOT DYSSOL_INLET_UNIT)
  message(STATUS "Dyssol end-to-end test: not registered (needs the Debian packages 'dyssol' and 'libdyssol-dev'; "
                 "DyssolC: ${DYSSOLC_EXECUTABLE}, materials database: ${DYSSOL_MATERIALS_DB}, standard units: "
                 "${DYSSOL_INLET_UNIT}, pressing unit built: '${GRANUPRESS_DYSSOL_UNIT_DIR}')")
  return()
endif()
get_filename_component(dyssol_standard_units ${DYSSOL_INLET_UNIT} DIRECTORY)

gp_test(test_dyssol_press test_dyssol_press.cpp)
add_dependencies(test_dyssol_press granupress_dyssol_press granupress)
target_compile_definitions(test_dyssol_press PRIVATE GP_DYSSOLC="${DYSSOLC_EXECUTABLE}"
  GP_DYSSOL_UNIT_DIR="${GRANUPRESS_DYSSOL_UNIT_DIR}" GP_DYSSOL_STANDARD_UNITS="${dyssol_standard_units}"
  GP_DYSSOL_MATERIALS="${DYSSOL_MATERIALS_DB}")
message(STATUS "Dyssol end-to-end test: registered (${DYSSOLC_EXECUTABLE})")
