#include "geo/import_watchdog.hpp"

#include <sstream>
#include <string>

#include <sqlite3.h>

namespace sunroute::geo::detail {
namespace {

std::string seconds_text(std::chrono::milliseconds ms) {
  std::ostringstream text;
  text << static_cast<double>(ms.count()) / 1000.0;
  return text.str();
}

int stop_when_due(void* dog) {
  return static_cast<ImportWatchdog*>(dog)->should_stop() ? 1 : 0;
}

}  // namespace

ImportWatchdog::ImportWatchdog(std::chrono::milliseconds timeout,
                               std::shared_ptr<const std::atomic<bool>> cancel)
    : timeout_(timeout),
      deadline_(std::chrono::steady_clock::now() + timeout),
      cancel_(std::move(cancel)),
      thread_([this] { run(); }) {}

ImportWatchdog::~ImportWatchdog() {
  {
    std::lock_guard lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool ImportWatchdog::due() const {
  if (trip_.load() != Trip::none) return true;
  Trip trip = Trip::none;
  if (cancel_ && cancel_->load())
    trip = Trip::cancelled;
  else if (std::chrono::steady_clock::now() >= deadline_)
    trip = Trip::timeout;
  if (trip == Trip::none) return false;
  Trip expected = Trip::none;
  trip_.compare_exchange_strong(expected, trip);
  return true;
}

void ImportWatchdog::run() {
  std::unique_lock lock(mutex_);
  while (!done_) {
    // Wakes at the deadline, and every kRepeat to see the cancel flag (and, once tripped, to
    // interrupt again: an interrupt reaches only the statement running when it is made).
    const auto next = std::min(deadline_, std::chrono::steady_clock::now() + kRepeat);
    wake_.wait_until(lock, next, [this] { return done_; });
    if (done_) break;
    if (due() && dataset_) GDALDatasetAbortSQL(GDALDataset::ToHandle(dataset_));
  }
}

ImportWatchdog::Watch::Watch(ImportWatchdog& dog, GDALDataset* dataset) : dog_(dog) {
  std::lock_guard lock(dog_.mutex_);
  dog_.dataset_ = dataset;
}

ImportWatchdog::Watch::~Watch() {
  std::lock_guard lock(dog_.mutex_);  // no interrupt is under way once this returns
  dog_.dataset_ = nullptr;
}

void ImportWatchdog::check(const Location& where) const {
  due();
  switch (trip_.load()) {
    case Trip::none:
      return;
    case Trip::timeout:
      throw GeoError(ErrorCode::too_big, where,
                     "reading took longer than the import's limit of " + seconds_text(timeout_) +
                         " s (a GeoPackage view that never ends?); nothing was imported");
    case Trip::cancelled:
      throw GeoError(ErrorCode::unavailable, where,
                     "the import was cancelled before it finished; nothing was imported");
  }
}

void check_geopackage_tables(const std::string& path, const Location& where, ImportWatchdog& dog) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return;  // GDAL says what is wrong with it
  }
  sqlite3_progress_handler(db, 1000, stop_when_due, &dog);
  std::string view;
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(db,
                         "SELECT name FROM sqlite_master WHERE type = 'view' AND "
                         "lower(substr(name, 1, 4)) = 'gpkg' ORDER BY name LIMIT 1",
                         -1, &statement, nullptr) == SQLITE_OK &&
      sqlite3_step(statement) == SQLITE_ROW)
    view = reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
  sqlite3_finalize(statement);
  sqlite3_close(db);
  dog.check(where);
  if (!view.empty())
    throw GeoError(ErrorCode::invalid_data, where,
                   "is not a GeoPackage that can be read: its " + view +
                       " is a view, where the GeoPackage standard has a table");
}

}  // namespace sunroute::geo::detail
