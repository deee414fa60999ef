#include "validation/report_io.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <vector>

#include "cr3bp/format.h"
#include "cr3bp/json_io.h"
#include "indirect/costate_estimate.h"

namespace lt3b::validation {
namespace {

using Json = nlohmann::json;

template <typename T, typename Write>
Json OrNull(const std::optional<T>& value, Write write) {
  return value ? write(*value) : Json(nullptr);
}

Json Number(double x) { return Json(x); }

Json AltitudesJson(const cr3bp::Altitudes& a) {
  return {{"earth", a.earth_km}, {"moon", a.moon_km}};
}

Json ApproxJson(const approx::ApproxSolution& s, const Report& r) {
  return {{"tf", s.tf},
          {"tf_days", r.Days(s.tf)},
          {"m_p", s.m_p},
          {"n_rev", s.n_rev},
          {"max_terminal_error", s.MaxTerminalError()},
          {"min_altitude_km", AltitudesJson(s.min_altitude)},
          {"polished", s.polished},
          {"seed", s.seed},
          {"wall_s", s.wall_s}};
}

// A touch's altitude is the re-integration's check of it; NaN (null) where the check is missing.
double TouchAltitudeKm(const shooting::IndirectSolution& s, std::size_t k) {
  return k < s.reintegration.touches.size() ? s.reintegration.touches[k].altitude_km : std::nan("");
}

Json TouchesJson(const shooting::IndirectSolution& s) {
  Json out = Json::array();
  for (std::size_t k = 0; k < s.touches.size(); ++k) {
    out.push_back(
        {{"t", s.touches[k].t}, {"nu", s.touches[k].nu}, {"altitude_km", TouchAltitudeKm(s, k)}});
  }
  return out;
}

Json IndirectJson(const shooting::RecordedExtremal& e, const Report& r) {
  const shooting::IndirectSolution& s = e.solution;
  const shooting::Reintegration& x = s.reintegration;
  return {{"tf", s.tf},
          {"tf_days", r.Days(s.tf)},
          {"m_p", s.m_p},
          {"n_rev", x.n_rev},
          {"converged", e.IsConverged()},
          {"status", shooting::ToString(e.record.status)},
          {"method", e.record.method},
          {"message", e.record.message},
          {"pos_err", x.pos_err},
          {"vel_err", x.vel_err},
          {"lm_tf", x.lm_tf},
          {"h0", x.h0},
          {"h_drift", x.h_drift},
          {"min_altitude_km", AltitudesJson(x.min_altitude)},
          {"touches", TouchesJson(s)},
          {"iterations", e.record.iterations},
          {"wall_s", e.record.wall_s}};
}

Json NoExtremalJson(const NoExtremal& n) {
  return {{"status", shooting::ToString(n.status)}, {"message", n.message}, {"wall_s", n.wall_s}};
}

Json PublishedJson(const cr3bp::PublishedResult& p, const Report& r) {
  return {{"tf", p.tf},
          {"tf_days", r.Days(p.tf)},
          {"m_p", OrNull(p.m_p, Number)},
          {"n_rev", p.n_rev},
          {"source", p.source}};
}

Json DifferenceJson(const Difference& d) {
  return {{"m_p_pct", OrNull(d.m_p_pct, Number)},
          {"tf_pct", d.tf_pct},
          {"n_rev", d.n_rev},
          {"same_family", d.same_family}};
}

Json PrintedJson(const cr3bp::PublishedErrors& e) {
  return {{"m_p_pct", e.m_p_pct}, {"tf_pct", e.tf_pct}, {"n_rev", e.n_rev}};
}

// ---- The tables, built once and drawn as Markdown or as fixed-width text.

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::string Percent(double x) { return Format("%+.4f %%", x); }

std::string Signed(int i) { return i == 0 ? "0" : Format("%+d", i); }

std::string Ours(double x) { return Format("%.6f", x); }

Table FiguresTable(const Report& r) {
  Table t;
  t.header = {
      "", "approximate (ours)", "indirect (ours)", "published approximate", "published indirect"};
  const auto& a = r.approx;
  const auto& i = r.indirect;
  const auto& pa = r.published_approx;
  const auto& pi = r.published_indirect;
  auto published = [](const std::optional<cr3bp::PublishedResult>& p,
                      const std::function<std::string(const cr3bp::PublishedResult&)>& cell) {
    return p ? cell(*p) : std::string("-");
  };
  auto published_m_p = [](const cr3bp::PublishedResult& p) {
    return p.m_p ? ShortestDecimal(*p.m_p) : std::string("-");
  };
  auto published_tf = [](const cr3bp::PublishedResult& p) { return ShortestDecimal(p.tf); };
  auto published_days = [&r](const cr3bp::PublishedResult& p) {
    return Format("%.3f", r.Days(p.tf));
  };
  auto published_n_rev = [](const cr3bp::PublishedResult& p) { return std::to_string(p.n_rev); };
  t.rows.push_back({"m_p",
                    a ? Ours(a->m_p) : "-",
                    i ? Ours(i->solution.m_p) : "-",
                    published(pa, published_m_p),
                    published(pi, published_m_p)});
  t.rows.push_back({"tf (TU)",
                    a ? Ours(a->tf) : "-",
                    i ? Ours(i->solution.tf) : "-",
                    published(pa, published_tf),
                    published(pi, published_tf)});
  t.rows.push_back({"tf (days)",
                    a ? Format("%.3f", r.Days(a->tf)) : "-",
                    i ? Format("%.3f", r.Days(i->solution.tf)) : "-",
                    published(pa, published_days),
                    published(pi, published_days)});
  t.rows.push_back({"N_rev",
                    a ? std::to_string(a->n_rev) : "-",
                    i ? std::to_string(i->solution.reintegration.n_rev) : "-",
                    published(pa, published_n_rev),
                    published(pi, published_n_rev)});
  // The same family without the bound, beside the constrained extremal.
  if (r.unconstrained) {
    const shooting::IndirectSolution& u = r.unconstrained->solution;
    t.header.insert(t.header.begin() + 3, "indirect, no altitude bound (ours)");
    const std::string cells[] = {Ours(u.m_p),
                                 Ours(u.tf),
                                 Format("%.3f", r.Days(u.tf)),
                                 std::to_string(u.reintegration.n_rev)};
    for (std::size_t row = 0; row < t.rows.size(); ++row) {
      t.rows[row].insert(t.rows[row].begin() + 3, cells[row]);
    }
  }
  return t;
}

std::vector<std::string> DifferenceRow(const std::string& name, const Difference& d) {
  // A distance between two families is shown, but never as if it were an error.
  auto cell = [&d](const std::optional<double>& pct) {
    if (!pct) return std::string("-");
    return d.same_family ? Percent(*pct) : "different family (" + Percent(*pct) + ")";
  };
  return {name, cell(d.m_p_pct), cell(d.tf_pct), Signed(d.n_rev)};
}

Table ErrorsTable(const Report& r) {
  Table t;
  t.header = {"error, 100 (a - b) / b", "m_p", "tf", "N_rev"};
  const Errors& e = r.errors;
  if (e.approx_vs_indirect) {
    t.rows.push_back(DifferenceRow("approximate vs indirect (ours)", *e.approx_vs_indirect));
  }
  if (e.approx_vs_published_approx) {
    t.rows.push_back(DifferenceRow("approximate (ours) vs published approximate",
                                   *e.approx_vs_published_approx));
  }
  if (e.indirect_vs_published_indirect) {
    t.rows.push_back(
        DifferenceRow("indirect (ours) vs published indirect", *e.indirect_vs_published_indirect));
  }
  if (e.published_approx_vs_published_indirect) {
    t.rows.push_back(DifferenceRow("published approximate vs indirect, recomputed",
                                   *e.published_approx_vs_published_indirect));
  }
  if (e.printed) {
    t.rows.push_back({"published approximate vs indirect, as printed",
                      Percent(e.printed->m_p_pct),
                      Percent(e.printed->tf_pct),
                      Signed(e.printed->n_rev)});
  }
  return t;
}

std::string AltitudeText(const cr3bp::Altitudes& a, const std::optional<double>& required_km) {
  return Format("minimum altitude %.1f km over the Earth, %.1f km over the Moon (%s)",
                a.earth_km,
                a.moon_km,
                std::string(ToString(CheckAltitudes(a, required_km))).c_str());
}

// The lines below the tables: what each of our solutions is worth, then the notes.
std::vector<std::string> Details(const Report& r) {
  std::vector<std::string> lines;
  lines.push_back(
      r.required_min_altitude_km
          ? Format("required minimum altitude over the Earth: %g km", *r.required_min_altitude_km)
          : std::string("required minimum altitude over the Earth: off"));
  if (const auto& a = r.approx) {
    lines.push_back(
        Format("approximate (ours): max terminal error %.3g (normalised), %s, %s, "
               "seed %llu, wall %.2f s",
               a->MaxTerminalError(),
               AltitudeText(a->min_altitude, r.required_min_altitude_km).c_str(),
               a->polished ? "polished" : "not polished",
               static_cast<unsigned long long>(a->seed),
               a->wall_s));
  }
  if (const auto& i = r.indirect) {
    const shooting::SolveRecord& record = i->record;
    const shooting::Reintegration& x = i->solution.reintegration;
    const std::string outcome =
        i->IsConverged() ? "converged"
                         : "NOT converged, " + std::string(shooting::ToString(record.status));
    lines.push_back(Format("indirect (ours): %s (%s), %d iterations, wall %.2f s",
                           outcome.c_str(),
                           record.message.c_str(),
                           record.iterations,
                           record.wall_s));
    lines.push_back(
        Format("indirect (ours) re-integrated: |r - rf| %.2e LU, |v - vf| %.2e VU, "
               "lm(tf) %.2e, H(0) %.2e, H drift %.2e, %s",
               x.pos_err,
               x.vel_err,
               x.lm_tf,
               x.h0,
               x.h_drift,
               AltitudeText(x.min_altitude, r.required_min_altitude_km).c_str()));
    const std::vector<shooting::Touch>& touches = i->solution.touches;
    for (std::size_t k = 0; k < touches.size(); ++k) {
      lines.push_back(
          Format("indirect (ours) touches the altitude bound at t = %.9f TU, altitude "
                 "%.9f km, nu = %.6e (d tf / d(R^2), LU^-2 TU)",
                 touches[k].t,
                 TouchAltitudeKm(i->solution, k),
                 touches[k].nu));
    }
  }
  if (const auto& n = r.no_extremal) {
    // "NOT converged" is the verdict the sweep runner takes a failed task's reason from.
    lines.push_back(Format("indirect (ours): NOT converged, no extremal: %s (%s), wall %.2f s",
                           std::string(shooting::ToString(n->status)).c_str(),
                           n->message.c_str(),
                           n->wall_s));
  }
  if (r.unconstrained) {
    const shooting::IndirectSolution& u = r.unconstrained->solution;
    std::string cost;
    if (r.indirect) {
      const double dt = r.indirect->solution.tf - u.tf;
      cost = Format("; the bound costs %+.6e TU (%+.1f s)", dt, dt * r.tu_s);
    }
    lines.push_back(
        Format("indirect without the altitude bound (the extremal the continuation on "
               "the bound started from): tf %.9f TU, N_rev %d, %s%s",
               u.tf,
               u.reintegration.n_rev,
               AltitudeText(u.reintegration.min_altitude, r.required_min_altitude_km).c_str(),
               cost.c_str()));
  }
  if (const auto& a = r.thrust_angle) {
    lines.push_back(
        Format("thrust direction, approximate vs indirect (ours) at equal t / tf: "
               "%.1f deg RMS, %.1f deg max, within %.1f deg for %.0f %% of the time",
               a->rms_deg,
               a->max_deg,
               a->most_deg,
               100.0 * indirect::kMostOfArc));
  }
  if (r.published_approx) lines.push_back("published approximate: " + r.published_approx->source);
  if (r.published_indirect) lines.push_back("published indirect: " + r.published_indirect->source);
  return lines;
}

std::string MarkdownTable(const Table& t) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string out = "|";
    for (const std::string& cell : cells) out += " " + cell + " |";
    return out + "\n";
  };
  std::string out = line(t.header) + "|---|";
  for (std::size_t c = 1; c < t.header.size(); ++c) out += "---:|";
  out += "\n";
  for (const auto& row : t.rows) out += line(row);
  return out;
}

// Columns padded to their widest cell: the first left-aligned, the numbers right-aligned.
std::string TextTable(const Table& t) {
  std::vector<std::size_t> width(t.header.size(), 0);
  auto measure = [&width](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c) width[c] = std::max(width[c], cells[c].size());
  };
  measure(t.header);
  for (const auto& row : t.rows) measure(row);
  auto line = [&width](const std::vector<std::string>& cells) {
    std::string out;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string pad(width[c] - cells[c].size(), ' ');
      out += c == 0 ? cells[c] + pad : "  " + pad + cells[c];
    }
    return out + "\n";
  };
  std::size_t total = 0;
  for (const std::size_t w : width) total += w + 2;
  std::string out = line(t.header) + std::string(total - 2, '-') + "\n";
  for (const auto& row : t.rows) out += line(row);
  return out;
}

}  // namespace

Json ToJson(const Report& r) {
  Json j;
  j["kind"] = "report";
  j["case"] = r.case_name;
  j["tu_s"] = r.tu_s;
  j["required_min_altitude_km"] = OrNull(r.required_min_altitude_km, Number);
  j["approx"] =
      OrNull(r.approx, [&r](const approx::ApproxSolution& s) { return ApproxJson(s, r); });
  auto indirect = [&r](const shooting::RecordedExtremal& e) { return IndirectJson(e, r); };
  j["indirect"] = OrNull(r.indirect, indirect);
  j["no_extremal"] = OrNull(r.no_extremal, NoExtremalJson);
  j["indirect_unconstrained"] = OrNull(r.unconstrained, indirect);
  auto published = [&r](const cr3bp::PublishedResult& p) { return PublishedJson(p, r); };
  j["published"] = {{"approx", OrNull(r.published_approx, published)},
                    {"indirect", OrNull(r.published_indirect, published)}};
  const Errors& e = r.errors;
  j["errors"] = {
      {"approx_vs_indirect", OrNull(e.approx_vs_indirect, DifferenceJson)},
      {"approx_vs_published_approx", OrNull(e.approx_vs_published_approx, DifferenceJson)},
      {"indirect_vs_published_indirect", OrNull(e.indirect_vs_published_indirect, DifferenceJson)},
      {"published_approx_vs_published_indirect",
       OrNull(e.published_approx_vs_published_indirect, DifferenceJson)},
      {"printed", OrNull(e.printed, PrintedJson)}};
  j["thrust_angle_deg"] = OrNull(r.thrust_angle, [](const ThrustAngle& a) {
    return Json{{"rms", a.rms_deg}, {"max", a.max_deg}, {"most", a.most_deg}};
  });
  j["notes"] = r.notes;
  return j;
}

// "Table 5" for 10 N, "Table 6" for 5 N and 2 N: the table the published columns come from.
std::string Title(const Report& r) {
  const std::string source = r.published_approx ? r.published_approx->source : "";
  const auto table = source.find("Table ");
  return "Case " + r.case_name + ": ours beside the published values" +
         (table == std::string::npos ? "" : " (" + source.substr(table) + ", recomputed)");
}

std::string ToMarkdown(const Report& r) {
  std::string out = "## " + Title(r) + "\n\n";
  out += MarkdownTable(FiguresTable(r)) + "\n";
  const Table errors = ErrorsTable(r);
  if (!errors.rows.empty()) out += MarkdownTable(errors) + "\n";
  for (const std::string& line : Details(r)) out += "- " + line + "\n";
  if (!r.notes.empty()) {
    out += "\n**Notes**\n\n";
    for (const std::string& note : r.notes) out += "- " + note + "\n";
  }
  return out;
}

std::string ToText(const Report& r) {
  std::string out = Title(r) + "\n\n";
  out += TextTable(FiguresTable(r)) + "\n";
  const Table errors = ErrorsTable(r);
  if (!errors.rows.empty()) out += TextTable(errors) + "\n";
  for (const std::string& line : Details(r)) out += line + "\n";
  if (!r.notes.empty()) {
    out += "\nNotes:\n";
    for (const std::string& note : r.notes) out += "- " + note + "\n";
  }
  return out;
}

}  // namespace lt3b::validation
