#include "app/gui/record_again.h"

#include <imgui.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace tendril::app {
namespace {

namespace fs = std::filesystem;

bool IsDirectory(const std::string& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// "s-2" -> "s" (and 2); "s" -> "s" (and 1).
std::string WithoutNumber(const std::string& stem, int* number) {
  *number = 1;
  const size_t dash = stem.rfind('-');
  if (dash == std::string::npos || dash == 0 || dash + 1 == stem.size()) return stem;
  for (size_t i = dash + 1; i < stem.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(stem[i]))) return stem;
  }
  if (stem.size() - dash - 1 > 6) return stem;  // a date or an id, not our suffix
  *number = std::stoi(stem.substr(dash + 1));
  return stem.substr(0, dash);
}

}  // namespace

std::string NextRecordingPath(const std::string& old_path, const std::string& typed) {
  const fs::path old = old_path.empty() ? fs::path("session.trec") : fs::path(old_path);
  fs::path folder = old.parent_path();
  if (!typed.empty()) {
    if (!IsDirectory(typed)) return typed;  // a file of the operator's own
    folder = typed;
  }
  int n = 1;
  const std::string stem = WithoutNumber(old.stem().string(), &n);
  const std::string ext = old.extension().string();
  for (int k = n + 1;; ++k) {
    const fs::path next = folder / (stem + "-" + std::to_string(k) + ext);
    if (!Exists(next)) return next.string();
  }
}

std::string RecordPathProblem(const std::string& path) {
  if (path.empty()) return "type a file or a folder to record to";
  if (IsDirectory(path)) return "";  // NextRecordingPath picks a free name in it
  if (Exists(path)) return path + " exists: choose another file (a recording never overwrites)";
  const fs::path folder = fs::path(path).parent_path();
  if (!folder.empty() && !IsDirectory(folder.string())) {
    return "the folder " + folder.string() + " does not exist";
  }
  return "";
}

std::optional<std::string> RecordAgain::Draw(const std::string& old_path, WidgetRects* rects) {
  std::optional<std::string> start;
  if (!open_) {
    if (ImGui::Button("Record to another file...")) {
      open_ = true;
      focus_ = true;
      problem_.clear();
      std::snprintf(path_, sizeof path_, "%s", NextRecordingPath(old_path).c_str());
    }
    rects->Item("record-again");
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip(
          "Go on recording into a new file from now on: it starts with the world "
          "as it is now and replays on its own");
    }
    return start;
  }
  ImGui::SetNextItemWidth(420);
  // Opened with the keyboard in it and its text selected: what is typed replaces the default.
  if (focus_) ImGui::SetKeyboardFocusHere();
  focus_ = false;
  ImGui::InputText("##record-again-path", path_, sizeof path_, ImGuiInputTextFlags_AutoSelectAll);
  rects->Item("record-again-path");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("A new file, or a folder (the next free name beside the old file's)");
  }
  ImGui::SameLine();
  if (ImGui::Button("Start")) {
    problem_ = RecordPathProblem(path_);
    if (problem_.empty()) start = NextRecordingPath(old_path, path_);
  }
  rects->Item("record-again-start");
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) Reset();
  if (!problem_.empty()) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "%s", problem_.c_str());
  }
  return start;
}

}  // namespace tendril::app
