#include "analysis/fronts.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shockdem::analysis {
namespace {

struct Bin {
    double x, up, s, rho, p, lambda, T;
};

// A profile built without lambda / T (older files, synthetic tests) has those vectors empty: NaN, not 0,
// so a missing field is never mistaken for "alpha at 0 K".
double bin_value(const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : std::nan(""); }

} // namespace

WaveProfile find_fronts(const Profile& p, const FrontOptions& opt) {
    WaveProfile w;
    w.time_s = p.time_s;
    // Occupied bins, dropping the first and last (partly filled at the body's surfaces).
    std::vector<Bin> b;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.count[i] > 0) b.push_back({p.x_m[i], p.up_m_s[i], p.sigma_xx_Pa[i], p.density_kg_m3[i], p.pressure_Pa[i],
                         bin_value(p.lambda, i), bin_value(p.temperature_K, i)});
    if (b.size() < 3) return w;
    b.erase(b.begin());
    b.pop_back();
    const int n = static_cast<int>(b.size());
    double umin = b[0].up, umax = b[0].up;
    for (const auto& x : b) {
        umin = std::min(umin, x.up);
        umax = std::max(umax, x.up);
    }
    const double range = umax - umin;
    std::vector<char> flat(n, 0);
    if (range < opt.min_jump_m_s) {
        std::fill(flat.begin(), flat.end(), 1);
    } else {
        for (int i = 0; i < n; ++i) {
            const int lo = std::max(0, i - opt.window), hi = std::min(n - 1, i + opt.window);
            double a = b[i].up, c = b[i].up;
            for (int k = lo; k <= hi; ++k) {
                a = std::min(a, b[k].up);
                c = std::max(c, b[k].up);
            }
            flat[i] = (c - a) < opt.flat_fraction * range;
        }
    }
    // Runs of flat bins, scanned from the right (ahead) to the left (behind), as bin ranges [first, last].
    struct Run {
        int first, last;
        double up_mean;
    };
    std::vector<Run> runs;
    for (int i = n - 1; i >= 0;) {
        if (!flat[i]) {
            --i;
            continue;
        }
        int j = i;
        while (j - 1 >= 0 && flat[j - 1]) --j;
        if (i - j + 1 >= opt.min_plateau_bins) {
            double u = 0;
            for (int k = j; k <= i; ++k) u += b[k].up;
            runs.push_back({j, i, u / (i - j + 1)});
        }
        i = j - 1;
    }
    // Merge neighbours with nearly equal levels (ringing behind a front), keeping the bins of both.
    std::vector<std::vector<int>> members;
    std::vector<double> level;  // bin-weighted mean velocity of each merged plateau (the merge test)
    for (const auto& r : runs) {
        const int nb = r.last - r.first + 1;
        // Ahead of the first front there is no ringing to merge: a run joins the undisturbed (rightmost) plateau only
        // at its own flatness, so a weak precursor (an elastic wave of a few per cent of the jump) stays a wave.
        const double merge = members.size() == 1 ? opt.flat_fraction : opt.merge_fraction;
        if (!members.empty() && std::abs(r.up_mean - level.back()) < merge * range) {
            const double a = static_cast<double>(members.back().size()), c = nb;
            level.back() = (a * level.back() + c * r.up_mean) / (a + c);
        } else {
            members.emplace_back();
            level.push_back(r.up_mean);
        }
        for (int k = r.first; k <= r.last; ++k) members.back().push_back(k);
    }
    // Each plateau's state: the MEDIAN of its bins, field by field. A flat run reaches a few bins into the gentle
    // top of a spread front (a transformation wave's ramp: at 900 m/s the bins at 449.5, 448.5, 444.8 m/s below a
    // 450.0 m/s plateau pass the flatness test), which drags a mean off the plateau (-0.6 % in u there); the median
    // is the plateau's own level as long as fewer than half its bins are such a tail.
    std::vector<double> buf;
    auto median = [&](const std::vector<int>& idx, double Bin::*field) {
        buf.clear();
        for (int k : idx) buf.push_back(b[k].*field);
        const std::size_t m = buf.size() / 2;
        std::nth_element(buf.begin(), buf.begin() + static_cast<long>(m), buf.end());
        if (buf.size() % 2 == 1) return buf[m];
        const double hi = buf[m];
        return 0.5 * (hi + *std::max_element(buf.begin(), buf.begin() + static_cast<long>(m)));
    };
    for (const auto& idx : members) {
        Plateau pl;
        const auto [lo, hi] = std::minmax_element(idx.begin(), idx.end());
        pl.x_left = b[*lo].x;
        pl.x_right = b[*hi].x;
        pl.bins = static_cast<int>(idx.size());
        pl.up_m_s = median(idx, &Bin::up);
        pl.sigma_xx_Pa = median(idx, &Bin::s);
        pl.density_kg_m3 = median(idx, &Bin::rho);
        pl.pressure_Pa = median(idx, &Bin::p);
        pl.lambda = median(idx, &Bin::lambda);
        pl.temperature_K = median(idx, &Bin::T);
        w.plateaus.push_back(pl);
    }
    // The ahead state must touch the right end; otherwise the leading wave has left the body (reflected).
    if (w.plateaus.empty()) return w;
    const double bin = b.size() > 1 ? b[1].x - b[0].x : 0.0;
    if (w.plateaus.front().x_right < b.back().x - 2.5 * bin) {
        w.plateaus.clear();
        return w;
    }
    // Fronts: between plateau k (ahead) and k+1 (behind), the rightmost crossing of the mid level at or left of
    // plateau k's left edge (the leading edge of the wave).
    for (std::size_t k = 0; k + 1 < w.plateaus.size(); ++k) {
        const Plateau& ahead = w.plateaus[k];
        const Plateau& behind = w.plateaus[k + 1];
        const double level = 0.5 * (ahead.up_m_s + behind.up_m_s);
        const double sign = behind.up_m_s > ahead.up_m_s ? 1.0 : -1.0;
        Front f{std::nan(""), level};
        for (int i = n - 1; i > 0; --i) {
            if (b[i].x > ahead.x_left || b[i - 1].x < behind.x_right) continue;
            const double g1 = sign * (b[i].up - level), g0 = sign * (b[i - 1].up - level);
            if (g1 <= 0.0 && g0 > 0.0) {
                f.x_m = b[i - 1].x + (b[i].x - b[i - 1].x) * g0 / (g0 - g1);
                break;
            }
        }
        if (std::isnan(f.x_m)) break;  // no clean crossing: stop at the waves found so far
        w.fronts.push_back(f);
    }
    w.plateaus.resize(w.fronts.size() + 1);
    return w;
}

LineFit fit_line(const std::vector<double>& t, const std::vector<double>& x) {
    if (t.size() != x.size()) throw std::invalid_argument("fit_line: sizes differ");
    LineFit f;
    f.points = static_cast<int>(t.size());
    if (t.size() < 2) return f;
    double tm = 0, xm = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        tm += t[i];
        xm += x[i];
    }
    tm /= static_cast<double>(t.size());
    xm /= static_cast<double>(t.size());
    double stt = 0, stx = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        stt += (t[i] - tm) * (t[i] - tm);
        stx += (t[i] - tm) * (x[i] - xm);
    }
    if (stt == 0.0) return f;
    f.speed = stx / stt;
    f.intercept = xm - f.speed * tm;
    double r2 = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        const double r = x[i] - (f.intercept + f.speed * t[i]);
        r2 += r * r;
    }
    f.rms_residual = std::sqrt(r2 / static_cast<double>(t.size()));
    return f;
}

} // namespace shockdem::analysis
