// The one table of planner parameters (docs/CONVENTIONS.md, Scenario and robot files): for every
// field of PlannerParams its scenario-file key, valid range, unit, the tooltip that cites the
// paper's equation and how the GUI shows it. The scenario reader and writer, the change
// description of parameter events and the GUI's planner panel all iterate it, so a new
// parameter is one row in param_table.cc.
#pragma once

#include <string>
#include <vector>

#include "core/planner/planner_params.h"

namespace tendril {

enum class ParamKind { kReal, kInteger, kChoice };

// An enum field: its names in files (index = the enum's value), the GUI's labels and access.
struct ParamChoice {
  const char* noun;  // "planner method": "unknown planner method 'x': ..." (nullptr: none)
  std::vector<const char*> names;          // as written in files
  std::vector<const char*> labels;         // combo labels in the GUI (empty: the names)
  const char* checkbox;                    // non-null: the GUI shows a checkbox for names[1]
  int (*get)(const PlannerParams&);        // the field as an index into names
  void (*set)(PlannerParams*, int index);  // index < names.size()
};

// How the GUI's planner panel (app/gui) shows a row.
enum class GuiSection { kHidden, kPaper, kWholeBody };
struct ParamGui {
  GuiSection section = GuiSection::kHidden;
  const char* label = nullptr;  // nullptr: the row's name
  double speed = 0;             // drag speed, in displayed units
  double lo = 0, hi = 0;        // drag / slider range, in displayed units
  const char* format = "%.4f";
  double scale = 1;  // displayed = scale * value ("eta x1e-7" shows 1e7 * eta)
};

// Whether the writer always writes a row, or only when it differs from PlannerParams{} (rows
// added after the paper's scenarios were recorded; their recordings stay byte-identical).
enum class ParamWrite { kAlways, kUnlessDefault };

struct ParamRow {
  const char* name = "";        // in change descriptions and the docs ("slowdown_clearance")
  const char* group = nullptr;  // the map of the planner section it is in ("slowdown"), or nullptr
  const char* key = "";         // its key there ("clearance")
  ParamKind kind = ParamKind::kReal;
  double PlannerParams::*real = nullptr;
  int PlannerParams::*integer = nullptr;
  const ParamChoice* choice = nullptr;
  // Valid range of kReal / kInteger rows; an infinite bound is no bound.
  double min = 0, max = 0;
  bool min_open = false, max_open = false;
  const char* unit = "";  // "m", "1/s", ... ("" if none)
  const char* tooltip = "";
  ParamWrite write = ParamWrite::kAlways;
  ParamGui gui;

  // The value as the writer writes it: the shortest decimal that reads back to the same double,
  // the integer, or the choice's name.
  std::string Exact(const PlannerParams& p) const;
  // The value for change descriptions ("%.6g" for numbers).
  std::string Short(const PlannerParams& p) const;
  bool Same(const PlannerParams& a, const PlannerParams& b) const;  // for change descriptions
  bool IsDefault(const PlannerParams& p) const;                     // bit for bit
  bool InRange(double v) const;
  // "'k' must be > 0", "'zeta' must be in [0, 1)", "'psp_per_segment' must be in 1..10".
  std::string RangeMessage() const;
  // "backbone or surface".
  std::string ChoiceList() const;
  // Sets a choice by name; false if unknown.
  bool SetChoice(const std::string& name, PlannerParams* p) const;
};

// Every field of PlannerParams once, in the order the writer writes them.
const std::vector<ParamRow>& PlannerParamTable();
// The `method` row's choice: the one list of planner method names (PlannerMethodName and
// ParsePlannerMethod read it).
const ParamChoice& PlannerMethodChoice();

}  // namespace tendril
