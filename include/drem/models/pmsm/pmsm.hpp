// drem/models/pmsm/pmsm.hpp: the PMSM model ([Pyrkin2023]): configuration, stage 1, the estimator.
#pragma once

#include "drem/models/pmsm/config.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "drem/models/pmsm/stage1.hpp"
