// The program that owns the test programs' precompiled headers (cmake/FacegraphTargets.cmake):
// CMake builds the header set with this file's flags, and every test reuses it.
int main() { return 0; }
