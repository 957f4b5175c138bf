#pragma once
// The deadline and the interrupt of one import (internal to geo/; includes GDAL). A file can
// make GDAL work for ever in a single call: a GeoPackage layer that is a view over an endless
// recursive CTE never returns its first feature, nor its count. Checking the clock between
// features cannot stop that, so a watchdog thread interrupts the dataset's SQL from outside:
// GDALDatasetAbortSQL, which the GeoPackage (and SQLite) driver implements with
// sqlite3_interrupt, makes the running sqlite3_step return SQLITE_INTERRUPT and GDAL's call
// return with an error. It is repeated every kRepeat until the dataset is closed, since an
// interrupt only reaches a statement that is running when it is made.
//
// The watchdog trips when the import's time is up or when its cancel flag is set (a server
// shutting down); the importer then turns what GDAL says into the trip's error (check()).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "geo/gdal_support.hpp"

namespace sunroute::geo::detail {

class ImportWatchdog {
 public:
  enum class Trip { none, timeout, cancelled };
  static constexpr std::chrono::milliseconds kRepeat{50};

  ImportWatchdog(std::chrono::milliseconds timeout,
                 std::shared_ptr<const std::atomic<bool>> cancel);
  ~ImportWatchdog();
  ImportWatchdog(const ImportWatchdog&) = delete;
  ImportWatchdog& operator=(const ImportWatchdog&) = delete;

  // While a Watch lives, a trip interrupts the dataset's SQL. Destroy it before the dataset.
  class Watch {
   public:
    Watch(ImportWatchdog& dog, GDALDataset* dataset);
    ~Watch();
    Watch(const Watch&) = delete;
    Watch& operator=(const Watch&) = delete;

   private:
    ImportWatchdog& dog_;
  };

  // Throws the trip's GeoError at `where` (too_big for the deadline, unavailable for a cancel)
  // when the time is up or the import is cancelled; else nothing.
  void check(const Location& where) const;
  // For an SQLite progress handler: true when the work should stop.
  bool should_stop() const { return due(); }

 private:
  void run();
  bool due() const;  // trips when the time is up or the cancel flag is set

  const std::chrono::milliseconds timeout_;
  const std::chrono::steady_clock::time_point deadline_;
  const std::shared_ptr<const std::atomic<bool>> cancel_;
  mutable std::atomic<Trip> trip_{Trip::none};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  GDALDataset* dataset_ = nullptr;  // under mutex_
  std::thread thread_;
};

// Before GDAL opens a GeoPackage (an open cannot be interrupted: there is no dataset yet): its
// metadata must be tables, as the standard says. GDAL's open queries gpkg_contents and the
// other gpkg_* tables, so a view among them (over an endless recursive CTE, say) would hang it.
// Throws GeoError(invalid_data) for such a view; a file SQLite cannot open is left to GDAL.
void check_geopackage_tables(const std::string& path, const Location& where, ImportWatchdog& dog);

}  // namespace sunroute::geo::detail
