// The run bar's answer to a failed recording (docs/USER_GUIDE.md, The GUI: recording failures):
// a button in the red banner opens a path field with the next free file beside the old one;
// Start hands the worker that path and the worker records there from its next cycle on.
#pragma once

#include <optional>
#include <string>

#include "app/gui/widget_rects.h"

namespace tendril::app {

// The file to record to next, beside `old_path` or in the folder `typed` names: "a/s.trec"
// gives "a/s-2.trec", then "a/s-3.trec" while those exist ("a/s-2.trec" gives "a/s-3.trec").
// A `typed` that is not a folder is the file itself.
std::string NextRecordingPath(const std::string& old_path, const std::string& typed = "");
// Why `path` cannot be recorded to ("" when it can): empty, an existing file (never
// overwritten), or a folder that is not there.
std::string RecordPathProblem(const std::string& path);

class RecordAgain {
 public:
  // Inside the banner: the button and, once pressed, the path field with Start and Cancel.
  // `old_path` is the file that failed. Returns the path to record to when Start is pressed
  // with a usable one; widgets are named in `rects` ("record-again", "record-again-path",
  // "record-again-start").
  std::optional<std::string> Draw(const std::string& old_path, WidgetRects* rects);
  // Why the last Start was refused ("" when it was not).
  const std::string& problem() const { return problem_; }
  // The banner went away (the new recording runs): closed, for the next failure.
  void Reset() { open_ = false, problem_.clear(); }

 private:
  bool open_ = false;
  bool focus_ = false;  // give the field the keyboard on the frame it opens
  char path_[512] = "";
  std::string problem_;  // why the last Start was refused
};

}  // namespace tendril::app
