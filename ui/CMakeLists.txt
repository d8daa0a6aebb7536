# ui/: the Qt6 node editor `facegraph-editor`. facegraph_ui holds everything but main() so the
# tests (tests/ui/) link the same code the application runs.
set(CMAKE_AUTOMOC ON)

# The inspector (viewport, timeline, plots) is its own library; OFF builds the editor without it.
option(FACEGRAPH_UI_VIEWS "Dock the inspector (ui/views/) in the editor" ON)
if(FACEGRAPH_UI_VIEWS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/views/CMakeLists.txt")
  add_subdirectory(views)
endif()

file(GLOB FACEGRAPH_UI_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/*.hpp")
list(REMOVE_ITEM FACEGRAPH_UI_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
add_library(facegraph_ui STATIC ${FACEGRAPH_UI_SOURCES})
target_include_directories(facegraph_ui PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(facegraph_ui
  PUBLIC facegraph_nodes facegraph_graph facegraph_core Qt6::Core Qt6::Gui Qt6::Widgets
  PRIVATE facegraph_io nlohmann_json::nlohmann_json facegraph_warnings)
if(TARGET facegraph_ui_views)
  target_link_libraries(facegraph_ui PUBLIC facegraph_ui_views)
  target_compile_definitions(facegraph_ui PUBLIC FACEGRAPH_HAS_UI_VIEWS=1)
endif()

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
  add_executable(facegraph-editor "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
  target_link_libraries(facegraph-editor PRIVATE facegraph_ui facegraph_warnings)
endif()
