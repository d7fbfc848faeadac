#include "workflow/wall_budget.h"

#include <fmt/format.h>

#include "workflow/option_names.h"

namespace granpack {

bool WallBudget::spent() const {
  return seconds_ > 0.0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count() >= seconds_;
}

std::string WallBudget::spent_message(std::uint64_t step) const {
  return fmt::format("wall-time budget {} s spent at step {}", option_value("max-time", fmt::format("{:g}", seconds_)), step);
}

void BudgetSink::write(const System& system, const nlohmann::json&, const ExtraStates&) {
  if (budget_.spent()) throw WallBudgetSpent(budget_.spent_message(system.step));
}

}  // namespace granpack
