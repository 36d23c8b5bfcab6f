// Name registry of the pressure solvers.
#include "hywave/pressure/solver.hpp"

#include <functional>
#include <map>
#include <stdexcept>

namespace hywave::pressure {

namespace {
using Factory = std::function<std::unique_ptr<PressureSolver>(double, int)>;
const std::map<std::string, Factory>& registry() {
  static const std::map<std::string, Factory> r = {
      {"cg_jacobi", make_jacobi_cg},
  };
  return r;
}
}  // namespace

std::vector<std::string> pressure_solver_names() {
  std::vector<std::string> names;
  for (const auto& [name, f] : registry()) names.push_back(name);
  return names;
}

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations) {
  const auto it = registry().find(name);
  if (it == registry().end()) throw std::invalid_argument("unknown pressure solver '" + name + "'");
  return it->second(tolerance, max_iterations);
}

}  // namespace hywave::pressure
