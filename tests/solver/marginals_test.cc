// Selected inversion (lieslam/solver/marginals.h) against a dense inverse of
// J^T J on small random systems, and against ceres::Covariance on a small
// SE(3) pose graph with a held pose, both perturbations; singular systems
// and misuse refused in words.
#include "lieslam/solver/marginals.h"

#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <ceres/covariance.h>
#include <ceres/problem.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "lieslam/factors/relative_pose_factor.h"
#include "lieslam/lie/manifold.h"
#include "lieslam/lie/se3.h"
#include "testing/random_states.h"

namespace lieslam {
namespace {

using ::testing::HasSubstr;

// A Jacobian with random blocks: a chain of `num_blocks` blocks of sizes
// cycling through {3, 6, 2, 1} (each link a residual of 4 rows on two
// neighbours), a prior row block on the first, and `num_extra` residuals
// between random pairs (which make fill and wide supernodes).
struct RandomSystem {
  ceres::CRSMatrix jacobian;
  std::vector<int> sizes;
  std::vector<std::pair<int, int>> pairs;  // the blocks each residual links
  std::vector<int> AllBlocks() const {
    std::vector<int> all(sizes.size());
    for (size_t a = 0; a < all.size(); ++a) all[a] = static_cast<int>(a);
    return all;
  }
};

RandomSystem MakeRandomSystem(int num_blocks, int num_extra, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  RandomSystem s;
  std::vector<int> start = {0};
  for (int a = 0; a < num_blocks; ++a) {
    s.sizes.push_back(std::vector<int>{3, 6, 2, 1}[a % 4]);
    start.push_back(start.back() + s.sizes.back());
  }
  const int n = start.back();
  std::vector<std::vector<int>> row_blocks;
  row_blocks.push_back({0});
  for (int a = 0; a + 1 < num_blocks; ++a) {
    row_blocks.push_back({a, a + 1});
    s.pairs.emplace_back(a, a + 1);
  }
  for (int e = 0; e < num_extra; ++e) {
    const int a = std::uniform_int_distribution<int>(0, num_blocks - 1)(rng);
    const int b = std::uniform_int_distribution<int>(0, num_blocks - 1)(rng);
    if (a == b) continue;
    row_blocks.push_back({std::min(a, b), std::max(a, b)});
    s.pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  s.jacobian.num_cols = n;
  s.jacobian.rows.push_back(0);
  for (const std::vector<int>& blocks : row_blocks) {
    // A prior needs full rank on its block; links have 4 rows (or the
    // smaller block's size plus one), enough with the chain for full rank.
    const int rows = blocks.size() == 1 ? s.sizes[blocks[0]] : 4;
    for (int r = 0; r < rows; ++r) {
      for (int block : blocks) {
        for (int c = start[block]; c < start[block + 1]; ++c) {
          s.jacobian.cols.push_back(c);
          s.jacobian.values.push_back(normal(rng));
        }
      }
      s.jacobian.rows.push_back(static_cast<int>(s.jacobian.cols.size()));
    }
  }
  s.jacobian.num_rows = static_cast<int>(s.jacobian.rows.size()) - 1;
  return s;
}

Eigen::MatrixXd Dense(const ceres::CRSMatrix& j) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(j.num_rows, j.num_cols);
  for (int r = 0; r < j.num_rows; ++r) {
    for (int e = j.rows[r]; e < j.rows[r + 1]; ++e) d(r, j.cols[e]) = j.values[e];
  }
  return d;
}

TEST(Marginals, EqualTheDenseInverseOnRandomSystemsWithFill) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    for (const auto& [num_blocks, num_extra] :
         std::vector<std::pair<int, int>>{{1, 0}, {7, 0}, {40, 30}, {120, 200}}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", " +
                   std::to_string(num_blocks) + " blocks");
      const RandomSystem s = MakeRandomSystem(num_blocks, num_extra, seed);
      const Marginals marginals(s.jacobian, s.sizes, s.AllBlocks(), s.pairs);
      const Eigen::MatrixXd dense = Dense(s.jacobian);
      const Eigen::MatrixXd h = dense.transpose() * dense;
      const Eigen::MatrixXd inverse =
          h.ldlt().solve(Eigen::MatrixXd::Identity(h.rows(), h.cols()));
      // The dense inverse and the selected one both lose about
      // cond(H) * 1e-16 relative to the largest entry; these random systems
      // have cond(H) up to about 1e6.
      const double tolerance = 1e-9 * inverse.cwiseAbs().maxCoeff();
      std::vector<int> start = {0};
      for (int size : s.sizes) start.push_back(start.back() + size);
      for (int a = 0; a < marginals.num_blocks(); ++a) {
        EXPECT_LT((marginals.Block(a) -
                   inverse.block(start[a], start[a], s.sizes[a], s.sizes[a]))
                      .cwiseAbs()
                      .maxCoeff(),
                  tolerance)
            << "block " << a;
      }
      for (const auto& [a, b] : s.pairs) {
        const Eigen::MatrixXd expected =
            inverse.block(start[a], start[b], s.sizes[a], s.sizes[b]);
        EXPECT_LT((marginals.Block(a, b) - expected).cwiseAbs().maxCoeff(),
                  tolerance);
        EXPECT_LT((marginals.Block(b, a) - expected.transpose())
                      .cwiseAbs()
                      .maxCoeff(),
                  tolerance);
      }
    }
  }
}

// Asking for a few blocks orders them last and computes only the part of the
// inverse they need; asking for many computes more of it. Either way the
// blocks are those of the full computation.
TEST(Marginals, OfASubsetEqualThoseOfTheWholeSet) {
  const RandomSystem s = MakeRandomSystem(120, 200, 4);
  const Marginals all(s.jacobian, s.sizes, s.AllBlocks());
  for (const std::vector<int>& subset :
       std::vector<std::vector<int>>{{119}, {0}, {5, 77}, {0, 1, 2, 3, 4, 5, 6,
                                                           7, 8, 9, 10, 11,
                                                           12, 13, 14, 15,
                                                           16, 17, 18, 19,
                                                           20, 21, 22, 23,
                                                           24, 25, 26, 27,
                                                           28, 29, 30, 31}}) {
    const Marginals some(s.jacobian, s.sizes, subset);
    for (int a : subset) {
      // Different orderings round differently: 1e-9 of the block's scale as
      // in the dense comparison above.
      EXPECT_LT((some.Block(a) - all.Block(a)).cwiseAbs().maxCoeff(),
                1e-9 * all.Block(a).cwiseAbs().maxCoeff())
          << "block " << a << " of a subset of " << subset.size();
    }
  }
}

TEST(Marginals, OfAFewBlocksIncludeTheirCrossCovarianceAnywhere) {
  const RandomSystem chain = MakeRandomSystem(40, 0, 2);
  const Marginals marginals(chain.jacobian, chain.sizes, {}, {{0, 39}});
  const Eigen::MatrixXd dense = Dense(chain.jacobian);
  const Eigen::MatrixXd inverse = (dense.transpose() * dense).inverse();
  const int last = chain.jacobian.num_cols - chain.sizes[39];
  EXPECT_LT((marginals.Block(0, 39) -
             inverse.block(0, last, chain.sizes[0], chain.sizes[39]))
                .cwiseAbs()
                .maxCoeff(),
            1e-9 * inverse.cwiseAbs().maxCoeff());
}

TEST(Marginals, ReportTheirTimingAndTheFactorSize) {
  const RandomSystem s = MakeRandomSystem(40, 30, 3);
  const Marginals marginals(s.jacobian, s.sizes, s.AllBlocks());
  EXPECT_GT(marginals.timing().nonzeros_in_factor, 0);
  EXPECT_GE(marginals.timing().invert, 0);
}

// A loop of SE(3) poses with relative-pose factors, pose 0 held.
template <Perturbation kSide>
struct PoseLoop {
  using Factor = RelativePoseFactor<SE3d, kSide, InvariantError::kLeft>;
  std::vector<std::array<double, SE3d::kNumParameters>> poses;
  ceres::Problem problem;
  explicit PoseLoop(int n) : poses(n) {
    std::mt19937 rng(11);
    std::vector<SE3d> truth;
    for (int i = 0; i < n; ++i) {
      truth.push_back(
          testing::RandomElement<SE3d>(rng, testing::AngleRegime::kRandom));
      // The estimate is off the measurements so that residuals are nonzero.
      const SE3d estimate =
          truth.back() *
          SE3d::Exp(testing::RandomTangent<SE3d>(
              rng, testing::AngleRegime::kRandom, 0.05) *
                    0.05);
      estimate.ToArray(poses[i].data());
      problem.AddParameterBlock(poses[i].data(), SE3d::kNumParameters,
                                new PerturbationManifold<SE3d, kSide>());
    }
    problem.SetParameterBlockConstant(poses[0].data());
    for (int i = 0; i < n; ++i) {
      for (int step : {1, 3}) {
        const int j = (i + step) % n;
        const Eigen::Matrix<double, 6, 6> information =
            testing::RandomInformation<6>(rng);
        problem.AddResidualBlock(
            new Factor(truth[i].Inverse() * truth[j],
                       information.llt().matrixU()),
            nullptr, poses[i].data(), poses[j].data());
      }
    }
  }
};

template <class Loop>
void ExpectEqualToCeresCovariance() {
  Loop loop(12);
  std::vector<const double*> blocks;
  for (size_t i = 1; i < loop.poses.size(); ++i) {
    blocks.push_back(loop.poses[i].data());
  }
  const std::vector<Eigen::MatrixXd> covariances =
      CovarianceBlocks(loop.problem, blocks);
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance reference(options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const double* block : blocks) pairs.emplace_back(block, block);
  ASSERT_TRUE(reference.Compute(pairs, &loop.problem));
  for (size_t k = 0; k < blocks.size(); ++k) {
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> expected;
    ASSERT_TRUE(reference.GetCovarianceBlockInTangentSpace(
        blocks[k], blocks[k], expected.data()));
    // RandomInformation has condition number <= 100 per factor: the two
    // computations agree to well within 1e-12 of the block's scale.
    EXPECT_LT((covariances[k] - expected).cwiseAbs().maxCoeff(),
              1e-12 * expected.cwiseAbs().maxCoeff())
        << "pose " << k + 1;
  }
}

TEST(CovarianceBlocks, EqualCeresCovarianceOnAPoseLoopRightPerturbation) {
  ExpectEqualToCeresCovariance<PoseLoop<Perturbation::kRight>>();
}

TEST(CovarianceBlocks, EqualCeresCovarianceOnAPoseLoopLeftPerturbation) {
  ExpectEqualToCeresCovariance<PoseLoop<Perturbation::kLeft>>();
}

TEST(CovarianceBlocks, RefuseAHeldBlockInWords) {
  PoseLoop<Perturbation::kRight> loop(5);
  try {
    CovarianceBlocks(loop.problem, {loop.poses[0].data()});
    FAIL() << "returned a covariance for the held pose";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("not a variable block"));
  }
}

TEST(CovarianceBlocks, NameTheBlockOfAnUnfixedGauge) {
  PoseLoop<Perturbation::kRight> loop(5);
  loop.problem.SetParameterBlockVariable(loop.poses[0].data());
  try {
    CovarianceBlocks(loop.problem, {loop.poses[1].data()});
    FAIL() << "returned covariances of a system with a free gauge";
  } catch (const SingularInformationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("J^T J is singular"));
    EXPECT_THAT(e.what(), HasSubstr("of block"));
    EXPECT_THAT(e.what(), HasSubstr("unfixed gauge"));
  }
}

TEST(Marginals, NameAnUnobservedCoordinate) {
  RandomSystem s = MakeRandomSystem(7, 0, 2);
  // Column 4 (coordinate 1 of block 1) appears in no residual.
  for (size_t e = 0; e < s.jacobian.cols.size(); ++e) {
    if (s.jacobian.cols[e] == 4) s.jacobian.values[e] = 0.0;
  }
  try {
    Marginals marginals(s.jacobian, s.sizes, s.AllBlocks());
    FAIL() << "returned covariances with an unobserved coordinate";
  } catch (const SingularInformationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("coordinate 1 of block 1 (of 7)"));
  }
}

TEST(Marginals, RefuseSizesThatDoNotFitAndPairsOffThePattern) {
  const RandomSystem s = MakeRandomSystem(7, 0, 2);
  std::vector<int> wrong = s.sizes;
  wrong.back() += 1;
  EXPECT_THROW(Marginals(s.jacobian, wrong, {0}), std::invalid_argument);
  EXPECT_THROW(Marginals(s.jacobian, s.sizes, {7}), std::invalid_argument);
  EXPECT_THROW(Marginals(s.jacobian, s.sizes, {}, {{2, 2}}), std::invalid_argument);
  // The two ends of a chain of forty share no residual and meet in no
  // supernode of its (fill-free) factor when every block is asked for. (Asked
  // for alone, the two would be ordered last, next to each other, and their
  // cross-covariance computed.)
  const RandomSystem chain = MakeRandomSystem(40, 0, 2);
  try {
    Marginals marginals(chain.jacobian, chain.sizes, chain.AllBlocks(),
                        {{0, 39}});
    FAIL() << "returned a block off the pattern";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("not on the factor's pattern"));
  }
  const Marginals marginals(s.jacobian, s.sizes, {3}, {{0, 1}});
  EXPECT_THROW(marginals.Block(0, 2), std::out_of_range);
  EXPECT_THROW(marginals.Block(2), std::out_of_range);
  EXPECT_NO_THROW(marginals.Block(3));
}

}  // namespace
}  // namespace lieslam
