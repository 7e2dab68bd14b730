// The core stage: plain data types, errors, mesh measures, config. The file
// formats are the io stage (cranio/io.h).
#pragma once

#include <cranio/core/assert.h>
#include <cranio/core/atomic_file.h>
#include <cranio/core/config.h>
#include <cranio/core/durable.h>
#include <cranio/core/error.h>
#include <cranio/core/landmarks.h>
#include <cranio/core/mesh.h>
#include <cranio/core/mesh_info.h>
#include <cranio/core/mesh_units.h>
#include <cranio/core/stopwatch.h>
#include <cranio/core/volume.h>

namespace cranio {
// Version of the cranio toolkit, e.g. "0.1.0".
const char* version();
}  // namespace cranio
