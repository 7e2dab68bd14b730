// The pipeline stage: what the commands orchestrate. It chains the stage
// libraries with one settings tree and writes their outputs, so that every
// command can be called (and tested) in process; `app/` only parses flags,
// calls one function here and prints its result (docs/architecture.md).
//
// Frames and units: inputs are read in the frame their request names and
// moved into patient LPS, mm; comparison outputs are in the subject's head
// frame (docs/conventions.md). Heavy libraries stay inside the stages.
#pragma once

#include <cranio/pipeline/atlas.h>
#include <cranio/pipeline/compare.h>
#include <cranio/pipeline/ct_surface.h>
#include <cranio/pipeline/demo.h>
#include <cranio/pipeline/features.h>
#include <cranio/pipeline/follow_up.h>
#include <cranio/pipeline/input_frame.h>
#include <cranio/pipeline/io_checks.h>
#include <cranio/pipeline/mesh_tools.h>
#include <cranio/pipeline/phantom.h>
#include <cranio/pipeline/register.h>
#include <cranio/pipeline/settings.h>
