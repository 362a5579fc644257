#pragma once
// The campaign directory (DESIGN §6, Campaigns): DIR/campaign.json (the
// record of every point), DIR/results/<point>.h5 and DIR/results.csv.
#include <filesystem>
#include <string>

#include "crater/v1/campaign.pb.h"
#include "study.hpp"

namespace crater::cli {

std::filesystem::path record_path(const std::filesystem::path& dir);
std::filesystem::path result_path(const std::filesystem::path& dir, const std::string& point);

// The record in DIR for this study: the one found there if it holds the same
// points (a rerun resumes it), a fresh one with every point pending if there
// is none. Throws std::runtime_error if DIR holds a different study.
v1::CampaignRecord open_record(const std::filesystem::path& dir, const Study& study, const std::string& backend);

// Reads DIR/campaign.json; throws std::runtime_error naming it.
v1::CampaignRecord read_record(const std::filesystem::path& dir);

// Writes DIR/campaign.json whole: temporary name, flush, rename.
void save_record(const std::filesystem::path& dir, const v1::CampaignRecord& record);

// DIR/results.csv: one row per point, its parameters and every /summary
// figure of its result (empty cells where a point has no result).
void write_results_csv(const std::filesystem::path& dir, const v1::CampaignRecord& record);

const char* point_state_text(v1::PointState state);
bool point_done(const v1::CampaignPoint& point);

}  // namespace crater::cli
