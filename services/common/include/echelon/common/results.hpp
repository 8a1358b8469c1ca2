// What a run writes: the trajectory CSV and the metrics JSON (shared by the recorder and the
// in-process runner, so both write byte-identical files for identical runs).
#pragma once

#include <string>
#include <vector>

#include "echelon/common/scenario.hpp"

namespace echelon::results {

// Columns: tick,t,robot,x,y,phi,speed,yaw_rate,wl,wr,x_d,y_d,error,tau_l,tau_r,status
void write_trajectory(const std::string& path, const std::vector<formation::TrajectoryRow>& rows);

void write_metrics(const std::string& path, const Scenario& scenario,
                   const std::vector<formation::TrajectoryRow>& rows, const std::string& mode);

}  // namespace echelon::results
