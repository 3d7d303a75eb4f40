sfx_add_plugin(laplace-eigenfunction SOURCES laplace_eigenfunction.cpp LIBRARIES Eigen3::Eigen)
