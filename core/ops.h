// Every op of the autodiff core, each with forward and backward (see core/tape.h for the tape).
#pragma once

#include "core/ops_conv.h"
#include "core/ops_elementwise.h"
#include "core/ops_fused.h"
#include "core/ops_linalg.h"
#include "core/ops_loss.h"
#include "core/ops_norm.h"
#include "core/ops_reduce.h"
#include "core/ops_shape.h"
#include "core/parameter.h"
#include "core/tape.h"
#include "core/tensor.h"
