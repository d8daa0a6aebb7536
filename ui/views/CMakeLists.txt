# ui/views/: what the editor shows of a node's values — the OpenGL viewport, the timeline and the
# Qt Charts plots — behind InspectorPanel (inspector_panel.hpp, the contract with ui/).
file(GLOB FACEGRAPH_UI_VIEWS_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/*.hpp")
add_library(facegraph_ui_views STATIC ${FACEGRAPH_UI_VIEWS_SOURCES})
set_target_properties(facegraph_ui_views PROPERTIES AUTOMOC ON)
target_include_directories(facegraph_ui_views PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/../..")
target_link_libraries(facegraph_ui_views
  PUBLIC Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets Qt6::Charts facegraph_nodes facegraph_core
  PRIVATE facegraph_warnings)
