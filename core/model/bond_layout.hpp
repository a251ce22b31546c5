// How the fast kernel walks a model's bonds. It lives with the Model, not the kernel, because
// the choice is made once per run (by measurement, core/run/stepping_plan.hpp) and has to be
// the same at every step and after a resume: the two walks sum forces in different orders.
#pragma once

namespace propice {

// Best: the lattice stencil wherever the model's bonds are one, else the partner-list rows. Rows:
// the partner-list rows always.
enum class BondLayout { Best, Rows };

}  // namespace propice
