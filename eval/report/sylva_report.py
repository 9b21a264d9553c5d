#!/usr/bin/python3
"""Sylva HTML report: one self-contained page for a sweep or for a single run.

    python3 sylva_report.py sweep SWEEP_DIR   ->  SWEEP_DIR/report/index.html (+ PNGs)
    python3 sylva_report.py run   RUN_DIR     ->  RUN_DIR/report/index.html   (+ PNGs)

Inputs.
A run folder (written by `sylva run`) holds gt.tum (ground truth, TUM lines `t x y z qx qy qz qw`,
`#` comments), est_keyframes.tum / est_scans.tum (SLAM estimates in their own frame, starting at
the origin; absent when the stack was disabled), metrics.json (headline metrics; `scored_trajectory`
names the scored estimate), timing.csv (per-scan timings, header line, `stamp_ns` and `total_ms`
columns), topdown.png (a map render) and run.json. Estimates are aligned to the truth with a
closed-form SE(3) Umeyama fit on time-associated positions (nearest truth stamp within 0.02 s).

A sweep folder holds results.sqlite (tables sweep, runs, params, metrics and, in newer databases,
curves and summaries) and runs/<id>/ run folders; `runs.folder` is relative to the sweep folder.

Every plot is written as a PNG into the report folder and embedded in index.html as a data: URI, so
index.html alone is complete. Output is deterministic for the same input. Bad input (missing
folder, missing or unreadable results.sqlite) prints one line `sylva report: <path>: <problem>` on
stderr and exits 2.
"""
import base64, csv, html, io, json, math, os, sqlite3, sys
from pathlib import Path

try:
    import matplotlib
except ImportError:  # a pyenv/venv python without Debian's python3-matplotlib: use the system one
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(__file__), *sys.argv[1:]])
    sys.exit("sylva report: matplotlib: not installed (run scripts/setup.sh)")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MAX_DT = 0.02  # s, truth/estimate time association
HEADLINE = ["ate_rmse_m", "ate_rot_rmse_deg", "rpe_trans_pct", "diverged", "latency_ms_median",
            "latency_ms_p95", "realtime_factor", "peak_rss_mb", "scored_trajectory", "loop_closures"]
ABLATION = ["ate_rmse_m", "ate_rot_rmse_deg", "rpe_trans_pct", "success", "latency_ms_median"]
SUMMARY_ORDER = ["auc_success", "eth3d_auc", "first_failure", "resilience", "throughput"]
CSS = """body{font-family:sans-serif;margin:1.5em auto;max-width:1100px;color:#222;padding:0 1em}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:1.6em}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:.2em .6em;font-size:.9em}
th{background:#f0f0f0;text-align:left}td.n{text-align:right;font-variant-numeric:tabular-nums}
img{max-width:100%;height:auto}.grid{display:flex;flex-wrap:wrap;gap:.5em}
.grid figure{margin:0}figcaption{font-size:.8em;color:#555}.note{color:#666;font-style:italic}"""
SCRIPT = """window.addEventListener("load", function () {
  var imgs = document.images, n = 0;
  for (var i = 0; i < imgs.length; i++) if (imgs[i].complete && imgs[i].naturalWidth > 0) n++;
  document.body.dataset.imagesLoaded = String(n);
  document.body.dataset.imagesTotal = String(imgs.length);
});"""


class BadInput(Exception):
    def __init__(self, path, what):
        super().__init__(f"{path}: {what}")


# ---------------------------------------------------------------- small helpers
def esc(s):
    return html.escape(str(s), quote=True)


def fmt(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if v.is_integer() and abs(v) < 1e15:
            return str(int(v))
        return f"{v:.1f}" if abs(v) >= 1000 else f"{v:.4g}"
    return str(v)


def is_number(s):
    try:
        return math.isfinite(float(s))
    except (TypeError, ValueError):
        return False


def table(headers, rows):
    out = ["<table>" + ("<tr>" + "".join(f"<th>{esc(h)}</th>" for h in headers) + "</tr>" if headers else "")]
    for row in rows:
        cells = []
        for v in row:
            num = isinstance(v, (int, float)) and not isinstance(v, bool)
            cells.append(f'<td class="n">{esc(fmt(v))}</td>' if num else f"<td>{esc(fmt(v))}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    return "\n".join(out) + "</table>"


def note(text):
    return f'<p class="note">{esc(text)}</p>'


class Page:
    """Collects HTML parts and PNGs; writes index.html and the PNG files into the report folder."""

    def __init__(self, out_dir, title):
        self.out, self.title, self.parts, self.pngs = Path(out_dir), title, [], {}

    def add(self, *parts):
        self.parts.extend(parts)

    def figure(self, fig, name, alt, href=None, caption=None):
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=100, metadata={"Software": None})
        plt.close(fig)
        self.pngs[name] = buf.getvalue()
        w, h = (int(round(x * 100)) for x in fig.get_size_inches())
        img = (f'<img src="data:image/png;base64,{base64.b64encode(self.pngs[name]).decode()}" '
               f'alt="{esc(alt)}" width="{w}" height="{h}">')
        if href:
            img = f'<a href="{esc(href)}">{img}</a>'
        cap = f"<figcaption>{esc(caption)}</figcaption>" if caption else ""
        return f"<figure>{img}{cap}</figure>"

    def write(self):
        self.out.mkdir(parents=True, exist_ok=True)
        for old in self.out.glob("*.png"):  # stale plots of an earlier report
            if old.name not in self.pngs:
                old.unlink()
        for name, data in self.pngs.items():
            (self.out / name).write_bytes(data)
        body = "\n".join(self.parts)
        doc = (f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
               f'<meta name="viewport" content="width=device-width, initial-scale=1">\n'
               f"<title>{esc(self.title)}</title>\n<style>\n{CSS}\n</style>\n</head>\n<body>\n"
               f"<h1>{esc(self.title)}</h1>\n{body}\n<script>\n{SCRIPT}\n</script>\n</body>\n</html>\n")
        (self.out / "index.html").write_text(doc, encoding="utf-8")
        return self.out / "index.html"


# ---------------------------------------------------------------- trajectories
def read_tum(path):
    """(N, 8) array of finite TUM rows sorted by time, or None when the file is missing/empty."""
    if not path.is_file():
        return None
    rows = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            parts = line.split()
            if len(parts) != 8 or parts[0].startswith("#"):
                continue
            try:
                rows.append([float(p) for p in parts])
            except ValueError:
                continue
    a = np.array(rows, dtype=float).reshape(-1, 8)
    a = a[np.all(np.isfinite(a), axis=1)]
    return a[np.argsort(a[:, 0], kind="stable")] if len(a) else None


def associate(est_t, gt_t, max_dt=MAX_DT):
    """Index of the nearest truth stamp for each estimate stamp, and a mask of those within max_dt."""
    i = np.clip(np.searchsorted(gt_t, est_t), 1, len(gt_t) - 1) if len(gt_t) > 1 else np.zeros(len(est_t), int)
    if len(gt_t) > 1:
        i = np.where(np.abs(gt_t[i - 1] - est_t) <= np.abs(gt_t[i] - est_t), i - 1, i)
    return i, np.abs(gt_t[i] - est_t) <= max_dt


def umeyama_se3(src, dst):
    """Rotation R and translation t minimising |dst - (R src + t)|^2 (no scale)."""
    if len(src) < 3:
        return np.eye(3), (dst - src).mean(axis=0) if len(src) else np.zeros(3)
    mu_s, mu_d = src.mean(axis=0), dst.mean(axis=0)
    u, _, vt = np.linalg.svd((dst - mu_d).T @ (src - mu_s) / len(src))
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(u) * np.linalg.det(vt)) or 1.0])
    r = u @ d @ vt
    return r, mu_d - r @ mu_s


def aligned_estimate(gt, est):
    """Estimate positions aligned to the truth: dict(t, xyz, err) over associated stamps, or None."""
    if gt is None or est is None:
        return None
    idx, ok = associate(est[:, 0], gt[:, 0])
    if not ok.any():
        return None
    src, dst = est[ok, 1:4], gt[idx[ok], 1:4]
    r, t = umeyama_se3(src, dst)
    xyz = src @ r.T + t
    return {"t": est[ok, 0], "xyz": xyz, "err": np.linalg.norm(xyz - dst, axis=1)}


def estimate_names(folder, metrics):
    scored = metrics.get("scored_trajectory") if isinstance(metrics, dict) else None
    names = [n for n in ("est_keyframes", "est_scans") if (folder / f"{n}.tum").is_file()]
    if scored in names:
        names.remove(scored)
        names.insert(0, scored)
    return names, scored


def plot_topdown(gt, estimates, title, size=(6, 4)):
    fig, ax = plt.subplots(figsize=size)
    if gt is not None:
        ax.plot(gt[:, 1], gt[:, 2], color="k", lw=1.2, label="truth")
    for i, (name, al) in enumerate(estimates):
        ax.plot(al["xyz"][:, 0], al["xyz"][:, 1], lw=1.0, ls="-" if i == 0 else "--", color=f"C{i}", label=name)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title, fontsize=8 if size[0] < 5 else 10)
    ax.tick_params(labelsize=7)
    if size[0] >= 5:
        ax.set_xlabel("x (m)"), ax.set_ylabel("y (m)"), ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------- run report
def read_metrics(folder):
    p = folder / "metrics.json"
    if not p.is_file():
        return {}
    try:
        m = json.loads(p.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise BadInput(p, f"not valid JSON ({e.msg} at line {e.lineno})")
    except (OSError, ValueError) as e:
        raise BadInput(p, f"unreadable ({e})")
    return m if isinstance(m, dict) else {}


def read_timing(folder):
    p = folder / "timing.csv"
    if not p.is_file():
        return None
    t, ms = [], []
    with open(p, newline="", encoding="utf-8", errors="replace") as f:
        for row in csv.DictReader(f):
            if is_number(row.get("stamp_ns")) and is_number(row.get("total_ms")):
                t.append(float(row["stamp_ns"]) * 1e-9)
                ms.append(float(row["total_ms"]))
    return (np.array(t), np.array(ms)) if t else None


def run_section_metrics(page, metrics, run_info):
    if not metrics:
        page.add("<h2>Metrics</h2>", note("No metrics.json in this run folder."))
        return
    page.add("<h2>Metrics</h2>", table(["metric", "value"], [(k, metrics.get(k)) for k in HEADLINE if k in metrics]))
    be = metrics.get("back_end")
    if isinstance(be, dict) and be:
        page.add("<h3>Back end</h3>", table(["key", "value"], sorted(be.items())))
    flight = run_info.get("flight") if isinstance(run_info, dict) else None
    if isinstance(flight, dict) and flight:
        page.add("<h3>Flight</h3>", table(["key", "value"], sorted(flight.items())))


def run_section_map(page, folder):
    p = folder / "topdown.png"
    if not p.is_file():
        return page.add("<h2>Map</h2>", note("No topdown.png in this run folder."))
    try:
        im = plt.imread(str(p))
    except Exception:  # noqa: BLE001 - a broken picture only loses this section
        return page.add("<h2>Map</h2>", note("topdown.png could not be read."))
    h, w = im.shape[:2]
    fig = plt.figure(figsize=(6, 6 * h / w))
    fig.add_axes([0, 0, 1, 1]).imshow(im, interpolation="antialiased")
    fig.axes[0].set_axis_off()
    page.add("<h2>Map</h2>", page.figure(fig, "map.png", "top-down map of the forest with the flown path",
                                         href="../topdown.png", caption="Downscaled; click for the full-size topdown.png."))


def run_section_trajectory(page, folder, metrics):
    page.add("<h2>Trajectory</h2>")
    gt = read_tum(folder / "gt.tum")
    names, scored = estimate_names(folder, metrics)
    if gt is None:
        return page.add(note("No ground truth (gt.tum) in this run folder."))
    ests = [(n, aligned_estimate(gt, read_tum(folder / f"{n}.tum"))) for n in names]
    ests = [(n + (" (scored)" if n == scored else ""), a) for n, a in ests if a is not None]
    if not ests:
        page.add(note("No estimate was written (SLAM stack disabled or no stamps matched the truth); truth only."))
    page.add(page.figure(plot_topdown(gt, ests, "top-down: truth vs SE(3)-aligned estimate"), "trajectory_xy.png",
                         "top-down x-y plot of truth and estimate"))
    if not ests:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for i, (n, a) in enumerate(ests):
        ax.plot(a["t"], a["err"], lw=1.0, color=f"C{i}", label=f"{n}: RMSE {math.sqrt(np.mean(a['err'] ** 2)):.3f} m")
    ax.set_xlabel("time (s)"), ax.set_ylabel("translation error (m)"), ax.legend(fontsize=8)
    ax.set_title("translation error after SE(3) alignment", fontsize=10)
    fig.tight_layout()
    rows = [(n, len(a["t"]), float(math.sqrt(np.mean(a["err"] ** 2))), float(a["err"].max())) for n, a in ests]
    page.add(page.figure(fig, "error.png", "translation error over time"),
             table(["estimate", "matched poses", "ATE RMSE (m)", "max error (m)"], rows))


def run_section_latency(page, folder):
    page.add("<h2>Latency</h2>")
    tm = read_timing(folder)
    if tm is None:
        return page.add(note("No timing.csv (or no stamp_ns/total_ms columns) in this run folder."))
    t, ms = tm
    med = float(np.median(ms))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t, ms, lw=0.8, color="C0", label="total_ms per scan")
    ax.axhline(med, color="C3", ls="--", lw=1.2, label=f"median {med:.1f} ms")
    ax.set_xlabel("time (s)"), ax.set_ylabel("latency (ms)"), ax.legend(fontsize=8)
    ax.set_title("per-scan latency", fontsize=10)
    fig.tight_layout()
    page.add(page.figure(fig, "latency.png", "per-scan latency over time"))


def run_report(folder):
    folder = Path(folder)
    if not folder.is_dir():
        raise BadInput(folder, "not a folder" if folder.exists() else "no such folder")
    if not (folder / "gt.tum").is_file() and not (folder / "metrics.json").is_file():
        raise BadInput(folder, "not a run folder (no gt.tum and no metrics.json)")
    metrics = read_metrics(folder)
    try:
        info = json.loads((folder / "run.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        info = {}
    info = info if isinstance(info, dict) else {}
    name = folder.resolve().name
    page = Page(folder / "report", f"Sylva run {name}")
    page.add(table(None, [("scenario", info.get("scenario")), ("seed", info.get("seed")),
                          ("stack", metrics.get("stack")), ("folder", name)]))
    run_section_metrics(page, metrics, info)
    run_section_map(page, folder)
    run_section_trajectory(page, folder, metrics)
    run_section_latency(page, folder)
    return page.write()


# ---------------------------------------------------------------- sweep report
def open_db(sweep):
    if not sweep.is_dir():
        raise BadInput(sweep, "not a folder" if sweep.exists() else "no such folder")
    db = sweep / "results.sqlite"
    if not db.is_file():
        raise BadInput(db, "missing (not a sweep folder)")
    try:
        con = sqlite3.connect(f"{db.resolve().as_uri()}?mode=ro", uri=True)
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    except sqlite3.Error as e:
        raise BadInput(db, f"unreadable database ({e})")
    missing = {"sweep", "runs", "params", "metrics"} - tables
    if missing:
        raise BadInput(db, f"not a Sylva results database (no table {', '.join(sorted(missing))})")
    return con, tables


def params_label(params):
    return ", ".join(f"{a}={v}" for a, v in sorted(params.items()))


def sweep_section_header(page, info, runs):
    ok = sum(1 for r in runs.values() if r["status"] == "ok")
    rows = [(k, info.get(k)) for k in ("name", "file", "base", "created_utc", "fingerprint", "success_ate_max_m")]
    rows += [("runs", len(runs)), ("ok", ok), ("failed", len(runs) - ok)]
    page.add(table(None, rows))


def sweep_section_failed(page, runs, params):
    page.add("<h2>Failed runs</h2>")
    bad = [r for r in runs.values() if r["status"] != "ok"]
    if not bad:
        return page.add(note("No run failed."))
    page.add(table(["run", "seed", "params", "exit code", "reason"],
                   [(r["id"], r["seed"], params_label(params.get(r["id"], {})), r["exit_code"], r["reason"]) for r in bad]))


def sweep_section_curves(page, con, tables):
    page.add("<h2>Robustness curves</h2>")
    if "curves" not in tables:
        return page.add(note("This database has no curves table (written by an older sylva); no robustness curves."))
    rows = con.execute("SELECT metric, level_axis, variant, level_value, n, mean, ci_low, ci_high FROM curves "
                       "ORDER BY metric, level_axis, variant, level_value, level").fetchall()
    if not rows:
        return page.add(note("The curves table is empty (no numeric sweep axis with results)."))
    groups = {}
    for m, axis, var, x, n, mean, lo, hi in rows:
        groups.setdefault((m, axis), {}).setdefault(var, []).append((x, mean, lo, hi))
    figs = []
    for k, ((metric, axis), variants) in enumerate(sorted(groups.items())):
        fig, ax = plt.subplots(figsize=(6, 4))
        means = [p[1] for pts in variants.values() for p in pts if p[1] is not None and p[1] > 0]
        # An error that explodes past a failure (metres to tens of metres) reads on a log axis.
        log = bool(means) and all(p[1] is None or p[1] > 0 for pts in variants.values() for p in pts) \
            and max(means) / min(means) > 50
        for i, (var, pts) in enumerate(sorted(variants.items())):
            x, mean, lo, hi = (np.array([np.nan if v is None else v for v in col], float) for col in zip(*pts))
            if log:
                lo = np.maximum(lo, mean / 10)  # a band reaching below zero: cut at a decade
            ax.plot(x, mean, marker="o", ms=3, color=f"C{i % 10}", label=var)
            ax.fill_between(x, lo, hi, color=f"C{i % 10}", alpha=0.2, lw=0)
        if log:
            ax.set_yscale("log")
        ax.set_xlabel(axis), ax.set_ylabel(metric + (" (log)" if log else "")), ax.legend(fontsize=7)
        ax.set_title(f"{metric} vs {axis} (mean, 95 % band over seeds)", fontsize=9)
        fig.tight_layout()
        figs.append(page.figure(fig, f"curve_{k:03d}.png", f"{metric} versus {axis}"))
    page.add('<div class="grid">', *figs, "</div>")


def sweep_section_summaries(page, con, tables):
    page.add("<h2>Summaries</h2>")
    if "summaries" not in tables:
        return page.add(note("This database has no summaries table (written by an older sylva); no summaries."))
    rows = con.execute("SELECT level_axis, variant, name, value FROM summaries ORDER BY level_axis, variant, name").fetchall()
    if not rows:
        return page.add(note("The summaries table is empty."))
    by_axis = {}
    for axis, var, name, value in rows:
        by_axis.setdefault(axis, {}).setdefault(var, {})[name] = value
    for axis, variants in sorted(by_axis.items()):
        names = sorted({n for v in variants.values() for n in v},
                       key=lambda n: (SUMMARY_ORDER.index(n) if n in SUMMARY_ORDER else len(SUMMARY_ORDER), n))
        body = [[var] + [("never" if n == "first_failure" and n in vals and vals[n] is None else vals.get(n))
                         for n in names] for var, vals in sorted(variants.items())]
        page.add(f"<h3>{esc(axis)}</h3>", table(["variant"] + names, body))


def sweep_section_ablation(page, con, runs, params):
    page.add("<h2>Ablation</h2>")
    labels = {}
    for rid, ps in params.items():
        for axis, v in ps.items():
            labels.setdefault(axis, set()).add(v)
    axes = sorted(a for a, vs in labels.items() if not all(is_number(v) for v in vs))
    if not axes:
        return page.add(note("The sweep has no non-numeric axis, so there is no ablation table."))
    values = {}
    for rid, name, v in con.execute("SELECT run_id, name, value FROM metrics WHERE name IN (%s)" % ",".join("?" * len(ABLATION)), ABLATION):
        if v is not None:
            values.setdefault(rid, {})[name] = v
    for rid, r in runs.items():  # a failed run without a success row still counts as a failure
        if r["status"] != "ok":
            values.setdefault(rid, {}).setdefault("success", 0.0)
    present = [m for m in ABLATION if any(m in v for v in values.values())]
    for axis in axes:
        body = []
        for label in sorted(labels[axis]):
            ids = [rid for rid, ps in params.items() if ps.get(axis) == label and rid in runs]
            row = [label, len(ids)]
            for m in present:
                xs = np.array([values[rid][m] for rid in ids if m in values.get(rid, {})], float)
                if not len(xs):
                    row.append(None)
                elif m == "success":
                    row.append(f"{100 * xs.mean():.0f} %")
                else:
                    row.append(f"{fmt(float(xs.mean()))} ± {fmt(float(xs.std(ddof=1)) if len(xs) > 1 else 0.0)}")
            body.append(row)
        head = ["success rate" if m == "success" else m + " (mean ± std)" for m in present]
        page.add(f"<h3>{esc(axis)}</h3>", table([axis, "runs"] + head, body))


def sweep_section_entropy(page, con):
    page.add("<h2>Association entropy</h2>")
    by_name = {}
    for name, v in con.execute("SELECT name, value FROM metrics WHERE name LIKE 'association.entropy%' "
                               "AND value IS NOT NULL ORDER BY name, run_id"):
        by_name.setdefault(name, []).append(v)
    if not by_name:
        return page.add(note("The stack reports no association metrics yet (no association.entropy* metric)."))
    vals = [v for vs in by_name.values() for v in vs]
    bins = np.histogram_bin_edges(vals, bins=min(30, max(5, len(vals) // 3)))
    fig, ax = plt.subplots(figsize=(6, 4))
    for i, (name, vs) in enumerate(sorted(by_name.items())):
        ax.hist(vs, bins=bins, color=f"C{i % 10}", alpha=0.6 if len(by_name) > 1 else 1.0, label=f"{name} ({len(vs)})")
    ax.set_xlabel("association entropy"), ax.set_ylabel("runs"), ax.legend(fontsize=7)
    ax.set_title("association.entropy* metrics over all runs", fontsize=10)
    fig.tight_layout()
    page.add(page.figure(fig, "entropy.png", "histogram of association entropy"))


def sweep_section_thumbnails(page, sweep, runs, params):
    page.add("<h2>Runs</h2>")
    ok = sorted(rid for rid, r in runs.items() if r["status"] == "ok")
    if not ok:
        return page.add(note("No run finished ok, so there are no trajectories to show."))
    if len(ok) > 12:
        page.add(note(f"Showing the first 12 of {len(ok)} ok runs (by id)."))
    figs, skipped = [], []
    for rid in ok[:12]:
        rel = runs[rid]["folder"] or f"runs/{rid}"
        folder = sweep / rel
        metrics = {}
        try:
            metrics = read_metrics(folder)
        except BadInput:
            pass
        gt = read_tum(folder / "gt.tum")
        names, _ = estimate_names(folder, metrics)
        al = aligned_estimate(gt, read_tum(folder / f"{names[0]}.tum")) if names else None
        if gt is None:
            skipped.append(rid)
            continue
        title = params_label(params.get(rid, {})).replace(", ", "\n") or rid
        fig = plot_topdown(gt, [(names[0], al)] if al else [], title, size=(3.2, 3.2))
        href = f"../{rel}/report/index.html" if (folder / "report" / "index.html").is_file() else None
        figs.append(page.figure(fig, f"thumb_{rid}.png", f"truth vs estimate for run {rid}", href=href,
                                caption=f"{rid} (seed {runs[rid]['seed']})"))
    page.add('<div class="grid">', *figs, "</div>")
    if skipped:
        page.add(note(f"No run folder or no gt.tum for: {', '.join(skipped)}."))


def sweep_report(sweep):
    sweep = Path(sweep)
    con, tables = open_db(sweep)
    try:
        runs = {r[0]: dict(zip(("id", "seed", "status", "reason", "exit_code", "folder"), r)) for r in
                con.execute("SELECT id, seed, status, reason, exit_code, folder FROM runs ORDER BY id")}
        params = {}
        for rid, axis, v in con.execute("SELECT run_id, axis, value FROM params ORDER BY run_id, axis"):
            params.setdefault(rid, {})[axis] = v
        info = dict(con.execute("SELECT key, value FROM sweep"))
        page = Page(sweep / "report", f"Sylva sweep {info.get('name') or sweep.resolve().name}")
        sweep_section_header(page, info, runs)
        sweep_section_failed(page, runs, params)
        sweep_section_curves(page, con, tables)
        sweep_section_summaries(page, con, tables)
        sweep_section_ablation(page, con, runs, params)
        sweep_section_entropy(page, con)
        sweep_section_thumbnails(page, sweep, runs, params)
    except sqlite3.Error as e:
        raise BadInput(sweep / "results.sqlite", f"unreadable database ({e})")
    finally:
        con.close()
    return page.write()


def main(argv):
    if len(argv) != 3 or argv[1] not in ("sweep", "run"):
        print("usage: sylva_report.py sweep SWEEP_DIR | run RUN_DIR", file=sys.stderr)
        return 2
    try:
        out = sweep_report(argv[2]) if argv[1] == "sweep" else run_report(argv[2])
    except BadInput as e:
        print(f"sylva report: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"sylva report: {e.filename or argv[2]}: {e.strerror or e}", file=sys.stderr)
        return 1
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
