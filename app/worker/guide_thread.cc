#include "app/worker/guide_thread.h"

#include <algorithm>
#include <exception>

#include "core/loop/guide_clearance.h"
#include "core/planner/planner.h"

namespace tendril::app {

GuideThread::~GuideThread() { Stop(); }

void GuideThread::Start() {
  if (thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
  }
  thread_ = std::thread([this] { Run(); });
}

void GuideThread::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  request_.reset();
  result_.reset();
}

bool GuideThread::TryRequest(std::unique_ptr<GuideRequest>* request) {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || request_ || result_) return false;
  request_ = std::move(*request);
  lock.unlock();
  wake_.notify_one();
  return true;
}

bool GuideThread::TryTakeResult(GuideResult* out) {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !result_) return false;
  *out = std::move(*result_);
  result_.reset();
  return true;
}

void GuideThread::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || (request_ && !result_); });
    if (stop_) return;
    const GuideRequest& r = *request_;
    lock.unlock();  // the request stays put while it is planned: TryRequest refuses meanwhile
    auto result = std::make_unique<GuideResult>();
    result->generation = r.generation;
    TakePlaces(r.world, &result->world);
    GuideParams gp;
    gp.margin = r.params.guide_margin;
    gp.time_budget = kWorkerGuideBudget;
    gp.max_iterations = 0;  // the time bounds it
    gp.seed = r.seed;
    auto path = std::make_shared<GuidePath>();
    try {
      const std::unique_ptr<ClearanceField> field = MakeClearanceField(r.scenario->robot, r.world);
      *path = PlanGuidePath(r.scenario->robot, GuidePlanningParams(r.scenario->robot, r.params), gp,
                            r.start, r.target, *field);
    } catch (const std::exception& e) {
      path->message = e.what();
    }
    result->path = std::move(path);
    lock.lock();
    request_.reset();
    result_ = std::move(result);
  }
}

}  // namespace tendril::app
