#include "lieslam/solver/init_strategy.h"

#include <stdexcept>

namespace lieslam {

const char* InitStrategyName(InitStrategy strategy) {
  switch (strategy) {
    case InitStrategy::kFile:
      return "file";
    case InitStrategy::kSpanningTree:
      return "spanning_tree";
    case InitStrategy::kChordal:
      return "chordal";
    case InitStrategy::kDeadReckoning:
      return "dead_reckoning";
    case InitStrategy::kIncremental:
      return "incremental";
    case InitStrategy::kFilter:
      return "filter";
    case InitStrategy::kTruth:
      return "truth";
    case InitStrategy::kCompare:
      return "compare";
  }
  return "";
}

InitStrategy ParseInitStrategy(const std::string& name,
                               std::initializer_list<InitStrategy> allowed) {
  std::string names;
  size_t i = 0;
  for (InitStrategy strategy : allowed) {
    if (name == InitStrategyName(strategy)) return strategy;
    names += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ");
    names += InitStrategyName(strategy);
    ++i;
  }
  throw std::invalid_argument("--init must be " + names + ", got '" + name +
                              "'");
}

}  // namespace lieslam
