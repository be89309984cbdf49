#pragma once
// The verification harness: a case computes measured values and compares each with a reference; every row
// says what that reference is (its basis, docs/verification.md "What a row is checked against").
//
// Verdicts:
//   PASS/FAIL - |measured - reference| <= tolerance (absolute, or relative to |reference|); the tolerance is
//               fixed a priori and justified where the check is written.
//   REPORT    - a statement of the study (or an experiment the model is not expected to match) shown next to
//               what the model gives, with the deviation in %; it cannot pass or fail. Basis `study`, always.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace shockdem::verify {

enum class Verdict { Pass, Fail, Report };
const char* verdict_name(Verdict v);

// What a PASS/FAIL row's reference is. Validation: analytic .. experiment. Consistency rows (round trips,
// identities, a design checked against its own calibration target, bit identity) are regression guards,
// counted apart and never summarised as validation. Study: the REPORT rows. None: a case that could not run
// (its one FAIL row carries the error).
enum class Basis {
    Analytic,      // a closed form derived and typed in the case
    Independent,   // the second implementation, verification/reference/ (Python, mpmath)
    Conservation,  // a conservation law (mass, momentum, energy) or a symmetry
    Convergence,   // an observed order against the scheme's order, or a finer run
    Experiment,    // measured data with its source, within a stated expected tolerance
    Consistency,   // round trip, identity, calibration target: not validation
    Study,         // REPORT: a statement of the study next to what its equations give
    None,          // the case raised an error or recorded nothing
};
inline constexpr std::size_t kBasisCount = 8;
const char* basis_name(Basis b);
inline constexpr Basis kValidationBases[] = {Basis::Analytic, Basis::Independent, Basis::Conservation,
                                             Basis::Convergence, Basis::Experiment};

struct Tolerance {
    double value = 0.0;
    bool relative = false;
    static Tolerance absolute(double v) { return {v, false}; }
    static Tolerance relative_to_reference(double v) { return {v, true}; }
};

struct CheckRow {
    std::string case_id;
    std::string id;        // unique within the run: "<case>/<check>"
    std::string quantity;  // what is measured, in words
    double measured = 0.0;
    double reference = 0.0;
    Tolerance tolerance;
    std::string unit;
    Verdict verdict = Verdict::Report;
    Basis basis = Basis::Study;
    std::string note;      // source of the reference, or what a REPORT row means
};

std::string format_tolerance(const CheckRow& r);

// A figure the report draws: lines and/or markers in one x-y frame.
struct Series {
    std::string label;
    std::vector<double> x, y;
    std::string style = "line";  // "line" | "markers"
};
struct Figure {
    std::string id;  // file stem
    std::string title, xlabel, ylabel;
    std::vector<Series> series;
    std::string caption;
};

// A data table a case wants in the report (and CSV), e.g. the phase boundary T(p).
struct DataTable {
    std::string id;
    std::string title;
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
};

// Where a long case says how far it has got while it runs (SuiteProgress, verify/suite_progress.hpp): `done` of
// `total` steps (e.g. the runs of a study), and what the last one was.
using ProgressSink = std::function<void(std::size_t done, std::size_t total, const std::string& what)>;

class CaseContext {
public:
    CaseContext(std::string case_id, bool quick, ProgressSink progress = {})
        : case_id_(std::move(case_id)), quick_(quick), progress_(std::move(progress)) {}
    bool quick() const { return quick_; }
    // A progress line while the case runs (nothing without a sink, e.g. --quiet). Callable from any thread.
    void progress(std::size_t done, std::size_t total, const std::string& what) const {
        if (progress_) progress_(done, total, what);
    }

    // PASS if |measured - reference| <= tolerance, else FAIL; `basis` says what the reference is.
    void check(Basis basis, const std::string& id, const std::string& quantity, double measured, double reference,
               Tolerance tol, const std::string& unit, const std::string& note = "");
    // A study statement compared and shown, neither passing nor failing (basis `study`).
    void report(const std::string& id, const std::string& quantity, double measured, double study_value,
                const std::string& unit, const std::string& note);
    void figure(Figure f) { figures_.push_back(std::move(f)); }
    void table(DataTable t) { tables_.push_back(std::move(t)); }

    const std::vector<CheckRow>& rows() const { return rows_; }
    const std::vector<Figure>& figures() const { return figures_; }
    const std::vector<DataTable>& tables() const { return tables_; }
    // A case that threw: one FAIL row with the message (basis None: nothing was compared).
    void fail_with_error(const std::string& message);
    // A reference the case needs is missing or unreadable (e.g. the experimental data file): one FAIL row with
    // the basis the comparison would have had, so the missing comparison turns the suite red.
    void fail_missing_reference(Basis basis, const std::string& id, const std::string& message);

private:
    std::string case_id_;
    bool quick_;
    ProgressSink progress_;
    std::vector<CheckRow> rows_;
    std::vector<Figure> figures_;
    std::vector<DataTable> tables_;
};

// A case's rough cost: seconds of one core of the reference machine (the 2-core development VM of
// docs/verification.md) at the CI size (--quick) and at full size, as measured when the case was last changed
// substantially. The suite starts the costliest cases first and estimates the time left from these
// (verify/suite_progress.hpp); no result depends on them.
struct Cost {
    double quick_s = 0.0;
    double full_s = 0.0;
    double at(bool quick) const { return quick ? quick_s : full_s; }
};

struct Case {
    Case() = default;
    Case(std::string id_, std::string title_, std::function<void(CaseContext&)> run_, Cost cost_ = {})
        : id(std::move(id_)), title(std::move(title_)), run(std::move(run_)), cost(cost_) {}
    std::string id;     // "thermo.boundary", matched by --only
    std::string title;  // one line for the report
    std::function<void(CaseContext&)> run;
    Cost cost;          // every registered case declares one (tests/verify/test_suite_progress.cpp)
};

} // namespace shockdem::verify
