// rbfvol._core.auto_classify (classify.cpp): registered by the module in core.cpp.
#pragma once
#include <nanobind/nanobind.h>

void rbfvol_bind_classify(nanobind::module_ &m);
