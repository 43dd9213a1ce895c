#pragma once
// Module header: every public header of cdbcm/io/, checkpoints, ParaView output, the FC2D reader, atomic
// files, the progress bar. Kept complete by tests/static/umbrella_check.cmake.

#include "cdbcm/io/atomic_file.hpp"
#include "cdbcm/io/checkpoint.hpp"
#include "cdbcm/io/fc2d_reader.hpp"
#include "cdbcm/io/fc2d_writer.hpp"
#include "cdbcm/io/progress_bar.hpp"
#include "cdbcm/io/vtk_writer.hpp"
