// What the worker does when the operator loads another scenario while it records
// (docs/CONVENTIONS.md, Recordings: record type 3): a new simulation of `name`, the "load"
// event and the scenario record, for the recording tests.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/record/recording.h"

namespace tendril::testing_support {

inline void LoadWhileRecording(std::unique_ptr<Simulation>* sim, RecordingWriter* w,
                               const std::string& name) {
  (*sim)->Stop();
  *sim = std::make_unique<Simulation>(LoadScenario(name));
  EXPECT_TRUE((*sim)->Start(nullptr));
  w->WriteEvent((*sim)->time(), EventKind::kLoad, name);
  w->WriteScenario(**sim);
}

}  // namespace tendril::testing_support
