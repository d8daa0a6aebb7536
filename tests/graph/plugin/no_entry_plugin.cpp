// A shared library that forgot FACEGRAPH_PLUGIN.
extern "C" int not_the_entry_point() {
  return 0;
}
