// Seeded random group elements and tangents for tests, in three regimes of
// rotation angle: random (|phi| uniform in (0.1, 3)), near zero
// (|phi| = 1e-9) and near pi (|phi| = pi - 1e-6).
#ifndef LIESLAM_TESTS_TESTING_RANDOM_STATES_H_
#define LIESLAM_TESTS_TESTING_RANDOM_STATES_H_

#include <Eigen/Core>
#include <cmath>
#include <random>

namespace lieslam::testing {

enum class AngleRegime { kRandom, kNearZero, kNearPi };

inline const char* AngleRegimeName(AngleRegime r) {
  switch (r) {
    case AngleRegime::kRandom:
      return "random";
    case AngleRegime::kNearZero:
      return "near_zero";
    case AngleRegime::kNearPi:
      return "near_pi";
  }
  return "";
}

constexpr AngleRegime kAllRegimes[] = {
    AngleRegime::kRandom, AngleRegime::kNearZero, AngleRegime::kNearPi};

inline double AngleFor(AngleRegime regime, std::mt19937& rng) {
  switch (regime) {
    case AngleRegime::kNearZero:
      return 1e-9;
    case AngleRegime::kNearPi:
      return M_PI - 1e-6;
    case AngleRegime::kRandom:
      break;
  }
  return std::uniform_real_distribution<double>(0.1, 3.0)(rng);
}

// A tangent of Group whose rotation part has the regime's angle and whose
// other entries are N(0, scale^2).
template <class Group>
typename Group::Tangent RandomTangent(std::mt19937& rng, AngleRegime regime,
                                      double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, 1.0);
  typename Group::Tangent xi;
  for (int i = 0; i < Group::kDof; ++i) xi(i) = scale * normal(rng);
  Eigen::Matrix<double, Group::kRotDof, 1> axis;
  for (int i = 0; i < Group::kRotDof; ++i) axis(i) = normal(rng);
  axis.normalize();
  xi.template head<Group::kRotDof>() = AngleFor(regime, rng) * axis;
  return xi;
}

template <class Group>
Group RandomElement(std::mt19937& rng, AngleRegime regime, double scale = 1.0) {
  return Group::Exp(RandomTangent<Group>(rng, regime, scale));
}

// A random symmetric positive-definite matrix with condition number <= 100,
// for non-diagonal information matrices.
template <int N>
Eigen::Matrix<double, N, N> RandomInformation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) a(i, j) = normal(rng);
  Eigen::Matrix<double, N, N> q =
      Eigen::HouseholderQR<Eigen::Matrix<double, N, N>>(a).householderQ();
  Eigen::Matrix<double, N, 1> eig;
  for (int i = 0; i < N; ++i)
    eig(i) = std::pow(10.0, std::uniform_real_distribution<double>(0, 2)(rng));
  return q * eig.asDiagonal() * q.transpose();
}

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_RANDOM_STATES_H_
