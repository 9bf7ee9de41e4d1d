# demcal_db: the SQLite store (studies, points, claims, results, provenance) and the
# per-point HDF5 series files. SQLite and HDF5 only.
file(GLOB DEMCAL_DB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(demcal_db STATIC ${DEMCAL_DB_SOURCES})
target_include_directories(demcal_db PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(demcal_db PUBLIC SQLite::SQLite3 demcal_hdf5 Threads::Threads)
