#pragma once
// The verification harness: a case computes measured values and compares each with an independent
// reference (analytic, conservation law, or published data with its source).
//
// Verdicts:
//   PASS/FAIL - |measured - reference| <= tolerance (absolute, or relative to |reference|); the tolerance is
//               justified where the check is written.
//   REPORT    - a statement of the study compared and shown with both numbers; it cannot pass or fail
//               (e.g. the study's value is not what its own equations give). The note says what follows.
#include <functional>
#include <string>
#include <vector>

namespace shockdem::verify {

enum class Verdict { Pass, Fail, Report };
const char* verdict_name(Verdict v);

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

class CaseContext {
public:
    CaseContext(std::string case_id, bool quick) : case_id_(std::move(case_id)), quick_(quick) {}
    bool quick() const { return quick_; }

    // PASS if |measured - reference| <= tolerance, else FAIL.
    void check(const std::string& id, const std::string& quantity, double measured, double reference, Tolerance tol,
               const std::string& unit, const std::string& note = "");
    // A study statement compared and shown, neither passing nor failing.
    void report(const std::string& id, const std::string& quantity, double measured, double study_value,
                const std::string& unit, const std::string& note);
    void figure(Figure f) { figures_.push_back(std::move(f)); }
    void table(DataTable t) { tables_.push_back(std::move(t)); }

    const std::vector<CheckRow>& rows() const { return rows_; }
    const std::vector<Figure>& figures() const { return figures_; }
    const std::vector<DataTable>& tables() const { return tables_; }
    void fail_with_error(const std::string& message);  // a case that threw: one FAIL row with the message

private:
    std::string case_id_;
    bool quick_;
    std::vector<CheckRow> rows_;
    std::vector<Figure> figures_;
    std::vector<DataTable> tables_;
};

struct Case {
    std::string id;     // "thermo.boundary", matched by --only
    std::string title;  // one line for the report
    std::function<void(CaseContext&)> run;
};

} // namespace shockdem::verify
