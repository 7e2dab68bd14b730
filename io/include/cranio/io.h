// The io stage: the mesh and landmark formats users bring, read and written.
// VTK (the .vtp/.vtk formats) stays inside this stage.
#pragma once

#include <cranio/io/landmark_io.h>
#include <cranio/io/mesh_io.h>
