// Hosts the precompiled Catch2 header of the test executables (tests/CMakeLists.txt); its main()
// is Catch2's, from sfx_test_support, and it has no tests.
