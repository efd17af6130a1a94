// The rows of a Monte Carlo run's trials.csv and iterations.csv
// (docs/MONTE_CARLO.md, "Output files"): written as the trials finish, read
// back by --resume and montecarlo-merge; with the trial keys' names and
// order and the number parsing the flags share. Apart from the run's other
// files (monte_carlo_files.h) so that the readers build without the solvers
// (tests/fuzz/trials_csv_fuzz.cc). Private to the studies target.
#ifndef LIESLAM_STUDIES_MONTE_CARLO_ROWS_H_
#define LIESLAM_STUDIES_MONTE_CARLO_ROWS_H_

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "studies/monte_carlo.h"

namespace lieslam::imu {

constexpr char kTrialsHeader[] =
    "sweep,level_index,level,trial,approach,jacobians,final_cost,iterations,"
    "converged,rmse_attitude_deg,rmse_velocity,rmse_position,rmse_gyro_bias,"
    "rmse_accel_bias,rmse_landmark,nees,time_s\n";
constexpr char kIterationsHeader[] =
    "sweep,level_index,level,trial,approach,jacobians,iteration,cost,"
    "rmse_attitude_deg,rmse_velocity,rmse_position,rmse_gyro_bias,"
    "rmse_accel_bias,rmse_landmark\n";

// Every sweep, in the order of Table 5.3.
inline constexpr NoiseSweep kAllSweeps[] = {
    NoiseSweep::kGyro, NoiseSweep::kAccel, NoiseSweep::kGyroBias,
    NoiseSweep::kAccelBias, NoiseSweep::kLandmark};

// One sweep by name; throws std::invalid_argument for another name.
NoiseSweep ParseOneSweep(const std::string& name);

std::vector<std::string> Split(const std::string& text, char separator);

// Whole-string number parsing; false on trailing garbage.
bool ParseDouble(const std::string& text, double* value);

// Whole-string integer parsing; false on trailing garbage or a value
// outside int.
bool ParseInt(const std::string& text, int* value);

// %.17g round-trips every double, so rows re-read by --resume and
// montecarlo-merge are written back byte for byte.
std::string Number(double value);

// A wall time in seconds to the microsecond (the time_s and mean_time_s
// columns), every digit of it: a fixed-size buffer would cut a large value
// that a damaged row holds and write back another number.
std::string Seconds(double seconds);

// A value that may be absent (the NEES without --nees or without a
// covariance): empty for NaN, so that no file holds "nan".
std::string OptionalNumber(double value);

std::string KeyColumns(const PlannedTrial& trial, const SolveResult& solve);

std::string AccuracyColumns(const Accuracy& r);

std::string TrialRows(const TrialResult& result);

std::string IterationRows(const TrialResult& result);

// The newline-terminated lines of a file's text after its header; a final
// line without a newline (an interrupted write) is dropped, and a text
// without a complete line has none. Throws InputError "NAME:1: ..." for
// another header.
std::vector<std::string> CompleteLines(std::istream& in,
                                       const std::string& name,
                                       const std::string& header);

// The solve rows of one trials.csv (its text `in`, `name` in the messages),
// by trial, each trial's solves in file order and without their iteration
// history. Throws InputError "NAME:LINE: what" for another header, a
// complete row that does not parse (its field count, a sweep, number or
// Jacobian mode that is not one, an approach outside 1..6, `converged`
// neither 0 nor 1) or a second row of one solve.
std::map<TrialKey, TrialResult> ReadTrialsCsv(std::istream& in,
                                              const std::string& name);

// Adds the rows of one iterations.csv to the histories of the solves of
// `trials` they continue (iteration = the history's length so far); rows
// of other trials or solves, which an interruption leaves before their
// trials.csv rows, are left out. Throws InputError "NAME:LINE: what" for
// another header or a complete row that does not parse.
void ReadIterationsCsv(std::istream& in, const std::string& name,
                       std::map<TrialKey, TrialResult>* trials);

}  // namespace lieslam::imu

#endif  // LIESLAM_STUDIES_MONTE_CARLO_ROWS_H_
