# demcal_studies: study files, units, validation and sweep expansion. nlohmann-json only;
# scenario names and parameter declarations reach it as plain data (a catalog) from runner/.
file(GLOB DEMCAL_STUDIES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(demcal_studies STATIC ${DEMCAL_STUDIES_SOURCES})
target_include_directories(demcal_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(demcal_studies PUBLIC nlohmann_json::nlohmann_json)
