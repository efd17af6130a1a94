// The list of every lieslam group, for typed test suites.
#ifndef LIESLAM_TESTS_TESTING_GROUPS_H_
#define LIESLAM_TESTS_TESTING_GROUPS_H_

#include <gtest/gtest.h>

#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/se2.h"
#include "lieslam/lie/se23.h"
#include "lieslam/lie/se3.h"
#include "lieslam/lie/so2.h"
#include "lieslam/lie/so3.h"

namespace lieslam::testing {

using AllGroups =
    ::testing::Types<SO2d, SE2d, SO3d, SE3d, SE23d, ExtendedPoseBiasd>;

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_GROUPS_H_
