"""The paper campaign: every case of cases/paper/ end to end (gencase -> engine -> postproc -> tables,
figures), locally (CPU, one GPU, several GPUs in parallel) or as a Slurm job array. See docs/campaign.md.

Run through the wrapper ``scripts/campaign`` (it uses the project's .venv python).

Layout of a campaign directory OUT:
  OUT/campaign.json        the manifest: cases, gencase overrides, backend, engine (one task reads it)
  OUT/NAME/                the case directory (gencase output, engine out/, gauges, compare/, vtk/)
  OUT/NAME/.done           JSON, written last and atomically: the case is finished (skipped next time)
  OUT/NAME/.failed         JSON: the step that failed, its exit status and the reason
  OUT/logs/NAME.log        everything the case's steps printed
  OUT/summary.csv, .md     one row per case and RMSE quantity (summary.png: the ratios to the paper)
  OUT/figures/figNN.png    the paper's Figs. 8-10, 13-23 whose cases were run (postproc figures)
  OUT/slurm/campaign.sbatch, OUT/slurm/jobid   with --slurm
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import shlex
import shutil
import signal
import socket
import struct
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Sequence

ROOT = Path(__file__).resolve().parents[1]
PAPER_DIR = ROOT / "cases" / "paper"
MANIFEST_FORMAT = "wcf-campaign 1"
DONE_FORMAT = "wcf-campaign-case 1"
SUMMARY_COLUMNS = ["case", "quantity", "this_code", "paper", "ratio", "status", "wall_s", "particles",
                   "backend", "card"]


class CampaignError(Exception):
    """A bad option or campaign directory; the message is printed as ``campaign: error: ...``."""


# --------------------------------------------------------------------------------------------------
# configuration

@dataclass(frozen=True)
class CaseSpec:
    """One case of a campaign: its XML file and the full list of gencase --set overrides."""

    name: str
    xml: str
    overrides: tuple[str, ...]
    weight: float | None = None  # cost estimate: particles * t_end / dt (for the ETA), None if unknown


@dataclass
class Manifest:
    """OUT/campaign.json: everything one per-case task needs, so every task runs the same command."""

    cases: list[CaseSpec]
    backend: str              # auto | cpu | cuda (auto is resolved by each task where it runs)
    threads: int | None       # engine --threads (None: run.conf's, or SLURM_CPUS_PER_TASK under Slurm)
    vtk: bool
    engine: str
    bin_dir: str              # where gencase and postproc are
    format: str = MANIFEST_FORMAT

    def to_json(self) -> str:
        d = asdict(self)
        d["cases"] = [asdict(c) | {"overrides": list(c.overrides)} for c in self.cases]
        return json.dumps(d, indent=1)

    @staticmethod
    def load(out: Path) -> "Manifest":
        path = out / "campaign.json"
        try:
            d = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise CampaignError(f"{path}: no campaign manifest (not a campaign directory)") from None
        except json.JSONDecodeError as e:
            raise CampaignError(f"{path}: not valid JSON: {e}") from None
        if d.get("format") != MANIFEST_FORMAT:
            raise CampaignError(f"{path}: format {d.get('format')!r}, expected {MANIFEST_FORMAT!r}")
        cases = [CaseSpec(c["name"], c["xml"], tuple(c["overrides"]), c.get("weight")) for c in d["cases"]]
        return Manifest(cases=cases, backend=d["backend"], threads=d["threads"], vtk=d["vtk"],
                        engine=d["engine"], bin_dir=d["bin_dir"])

    def case(self, key: str) -> CaseSpec:
        """A case by name or by its index in the manifest (Slurm's SLURM_ARRAY_TASK_ID)."""
        if key.isdigit():
            i = int(key)
            if i >= len(self.cases):
                raise CampaignError(f"task index {i} out of range: the campaign has {len(self.cases)} cases")
            return self.cases[i]
        for c in self.cases:
            if c.name == key:
                return c
        raise CampaignError(f"no case {key!r} in the campaign (cases: {', '.join(c.name for c in self.cases)})")


def paper_cases() -> list[Path]:
    """cases/paper/*.xml in name order."""
    return sorted(PAPER_DIR.glob("*.xml"))


def select_cases(spec: str, available: Sequence[Path]) -> list[Path]:
    """--cases LIST|all: comma-separated names; a name matches a case file's stem exactly, or else every
    stem it is a prefix of followed by '_' or a letter (``test04`` -> test04a_..., test04b_...)."""
    if spec.strip() == "all":
        return list(available)
    chosen: list[Path] = []
    for name in (s.strip() for s in spec.split(",")):
        if not name:
            continue
        exact = [p for p in available if p.stem == name]
        hits = exact or [p for p in available if p.stem.startswith(name)
                         and len(p.stem) > len(name) and (p.stem[len(name)] == "_" or p.stem[len(name)].isalpha())]
        if not hits:
            raise CampaignError(f"--cases: no case {name!r} in {PAPER_DIR} "
                                f"(cases: {', '.join(p.stem for p in available)})")
        chosen += [p for p in hits if p not in chosen]
    if not chosen:
        raise CampaignError("--cases: empty list")
    return chosen


def split_overrides(sets: Sequence[str], names: Sequence[str]) -> tuple[list[str], dict[str, list[str]]]:
    """--set NAME=VALUE applies to every case; --set CASE:NAME=VALUE only to case CASE."""
    common: list[str] = []
    per_case: dict[str, list[str]] = {}
    for s in sets:
        if "=" not in s:
            raise CampaignError(f"--set {s!r}: expected NAME=VALUE or CASE:NAME=VALUE")
        lhs = s.split("=", 1)[0]
        if ":" in lhs:
            case, rest = s.split(":", 1)
            if case not in names:
                raise CampaignError(f"--set {s!r}: no case {case!r} in this campaign ({', '.join(names)})")
            per_case.setdefault(case, []).append(rest)
        else:
            common.append(s)
    return common, per_case


def case_overrides(dp: float | None, t_end: float | None, common: Sequence[str],
                   own: Sequence[str]) -> tuple[str, ...]:
    """The gencase --set list of one case, in order: --dp, --t-end, common sets, the case's own."""
    out: list[str] = []
    if dp is not None:
        out.append(f"particles.dp={dp:g}")
    if t_end is not None:
        out.append(f"run.t_end={t_end:g}")
    return tuple(out + list(common) + list(own))


def estimate_weight(xml: str, overrides: Sequence[str]) -> float | None:
    """particles x t_end / dt from ``gencase inspect --json`` (in-process): the relative cost of a case
    for the ETA. None when the case does not inspect (it will fail at gencase and say why)."""
    try:
        from gencase import cli as gencase_cli  # type: ignore[import-not-found]
    except ImportError:
        return None
    argv = ["inspect", xml, "--json"] + [a for o in overrides for a in ("--set", o)]
    buf = io.StringIO()
    try:
        with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(io.StringIO()):
            rc = gencase_cli.main(argv)
        if rc:
            return None
        info = json.loads(buf.getvalue())
        n = float(info["case"]["particles_total"])
        t = float(info["inputs"]["duration_s"])
        dt = float(info["case"]["dt_estimate_s"])
        return n * t / dt if dt > 0 else None
    except (Exception, SystemExit):  # a bad case: gencase itself will report it in the task
        return None


# --------------------------------------------------------------------------------------------------
# devices

@dataclass(frozen=True)
class Gpu:
    index: int
    name: str


def list_gpus() -> list[Gpu]:
    """GPUs from ``nvidia-smi -L`` ("GPU 0: NVIDIA H100 80GB HBM3 (UUID: ...)"); [] without nvidia-smi."""
    exe = shutil.which("nvidia-smi")
    if not exe:
        return []
    try:
        r = subprocess.run([exe, "-L"], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return []
    if r.returncode != 0:
        return []
    return parse_nvidia_smi_l(r.stdout)


def parse_nvidia_smi_l(text: str) -> list[Gpu]:
    gpus = []
    for line in text.splitlines():
        line = line.strip()
        if line.startswith("GPU ") and ":" in line:
            idx, rest = line[4:].split(":", 1)
            if idx.strip().isdigit():
                gpus.append(Gpu(int(idx), rest.split("(UUID")[0].strip()))
    return gpus


def visible_gpus(gpus: Sequence[Gpu], env: dict[str, str]) -> list[Gpu]:
    """The GPUs a process sees under CUDA_VISIBLE_DEVICES (indices; unset: all; empty: none)."""
    cvd = env.get("CUDA_VISIBLE_DEVICES")
    if cvd is None:
        return list(gpus)
    by_index = {g.index: g for g in gpus}
    out = []
    for tok in cvd.split(","):
        tok = tok.strip()
        if tok.isdigit() and int(tok) in by_index:
            out.append(by_index[int(tok)])
        elif tok and not tok.isdigit():
            out.append(Gpu(-1, tok))  # a UUID or MIG name: keep it as the card's name
    return out


def resolve_backend(requested: str, gpus: Sequence[Gpu]) -> str:
    """auto -> cuda when a GPU is visible, else cpu."""
    if requested == "auto":
        return "cuda" if gpus else "cpu"
    return requested


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "cpu"


# --------------------------------------------------------------------------------------------------
# one case (the task: the same command locally and in a Slurm array)

@dataclass
class StepResult:
    name: str
    rc: int
    seconds: float


def particle_count(particles_bin: Path) -> int:
    """n of the WCFSNAP header (docs/formats.md section 1: u64 at offset 16)."""
    with open(particles_bin, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"WCFSNAP\0":
        raise CampaignError(f"{particles_bin}: not a WCFSNAP file")
    return struct.unpack_from("<Q", head, 16)[0]


def write_json_atomic(path: Path, data: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def last_lines(path: Path, n: int = 5) -> str:
    try:
        lines = [l for l in path.read_text(encoding="utf-8", errors="replace").splitlines() if l.strip()]
    except OSError:
        return ""
    return "\n".join(lines[-n:])


def done_record(case_dir: Path) -> dict | None:
    try:
        return json.loads((case_dir / ".done").read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return None


def is_done(case_dir: Path, spec: CaseSpec) -> bool:
    """Finished with the same XML and overrides (a changed setting reruns the case)."""
    rec = done_record(case_dir)
    return bool(rec) and rec.get("xml") == spec.xml and list(rec.get("overrides", [])) == list(spec.overrides)


def run_task(out: Path, key: str, env: dict[str, str] | None = None) -> int:
    """Run one case of the manifest end to end; 0 on success, 1 on failure (.failed written)."""
    env = dict(os.environ if env is None else env)
    m = Manifest.load(out)
    spec = m.case(key)
    case_dir = out / spec.name
    logs = out / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    log_path = logs / f"{spec.name}.log"
    if is_done(case_dir, spec):
        print(f"{spec.name}: already done ({case_dir / '.done'})")
        return 0
    gpus = visible_gpus(list_gpus(), env)
    backend = resolve_backend(m.backend, gpus)
    threads = m.threads
    if threads is None and env.get("SLURM_CPUS_PER_TASK", "").isdigit():
        threads = int(env["SLURM_CPUS_PER_TASK"])
    card = ", ".join(g.name for g in gpus) if backend == "cuda" else f"{cpu_name()} ({threads or os.cpu_count()} threads)"
    if case_dir.exists():
        shutil.rmtree(case_dir)  # a failed or outdated attempt: start clean (gencase needs a fresh dir)
    bin_dir = Path(m.bin_dir)
    started = time.time()
    steps: list[StepResult] = []
    n_particles: int | str = ""
    with open(log_path, "w", encoding="utf-8") as log:
        def say(msg: str) -> None:
            log.write(msg + "\n")
            log.flush()

        def step(name: str, argv: list[str]) -> bool:
            say(f"== {name}: {shlex.join(argv)}")
            t0 = time.time()
            try:
                rc = subprocess.run(argv, stdout=log, stderr=subprocess.STDOUT, env=env,
                                    cwd=str(out)).returncode
            except OSError as e:
                say(f"cannot run {argv[0]}: {e}")
                rc = 127
            dt = time.time() - t0
            steps.append(StepResult(name, rc, dt))
            say(f"== {name}: exit {rc} after {dt:.1f} s")
            return rc == 0

        def fail(name: str) -> int:
            rc = steps[-1].rc if steps else 1
            reason = last_lines(log_path, 6)
            write_json_atomic(case_dir / ".failed" if case_dir.is_dir() else _failed_path(out, spec),
                              {"format": DONE_FORMAT, "case": spec.name, "status": "failed", "step": name,
                               "rc": rc, "reason": reason, "log": str(log_path),
                               "wall_s": round(time.time() - started, 3), "particles": n_particles,
                               "backend": backend, "card": card,
                               "xml": spec.xml, "overrides": list(spec.overrides)})
            say(f"== FAILED at {name} (exit {rc})")
            return 1

        say(f"== case {spec.name} ({spec.xml}) on {socket.gethostname()}, backend {backend}, card {card}")
        say(f"== overrides: {' '.join(spec.overrides) or '(none)'}")
        sets = [a for o in spec.overrides for a in ("--set", o)]
        if not step("gencase", [str(bin_dir / "gencase"), spec.xml, str(case_dir), "--force", *sets]):
            case_dir.mkdir(parents=True, exist_ok=True)
            return fail("gencase")
        try:
            n = n_particles = particle_count(case_dir / "particles.bin")
            doc = json.loads((case_dir / "case.json").read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError, CampaignError) as e:
            say(f"gencase output unreadable: {e}")
            steps.append(StepResult("gencase-output", 1, 0.0))
            return fail("gencase-output")
        engine = [m.engine, str(case_dir), "--backend", backend]
        if threads is not None:
            engine += ["--threads", str(threads)]
        if not step("engine", engine):
            return fail("engine")
        pp = str(bin_dir / "postproc")
        if doc.get("gauges"):
            # a case with in-run probes (run.probe_dt > 0) has its gauge series from them, at the
            # probe rate, without a pass over the snapshots (postproc compare likewise)
            probes = float(doc.get("config", {}).get("run", {}).get("probe_dt", 0.0) or 0.0) > 0
            if not step("gauges", [pp, "gauges", str(case_dir)] + (["--probes"] if probes else [])):
                return fail("gauges")
            if not step("plot", [pp, "plot", str(case_dir)]):
                return fail("plot")
        waves = (doc.get("waves") or {}).get("kind", "none")
        current = (doc.get("current") or {}).get("kind", "none")
        if waves != "none" or current != "none":   # wave cases: RMSE; current-only: mean profiles
            if not step("compare", [pp, "compare", str(case_dir)]):
                return fail("compare")
        if m.vtk:
            if not step("vtk", [pp, "vtk", str(case_dir), "-q"]):
                return fail("vtk")
        t_end = float(doc.get("config", {}).get("run", {}).get("t_end", float("nan")))
        wall = time.time() - started
        rec = {"format": DONE_FORMAT, "case": spec.name, "status": "done", "xml": spec.xml,
               "overrides": list(spec.overrides), "backend": backend, "card": card,
               "host": socket.gethostname(), "particles": n, "t_end": t_end, "wave_kind": waves,
               "wall_s": round(wall, 3),
               "engine_s": round(sum(s.seconds for s in steps if s.name == "engine"), 3),
               "steps": {s.name: round(s.seconds, 3) for s in steps},
               "weight": spec.weight,
               "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        write_json_atomic(case_dir / ".done", rec)   # written last: the case is complete
        say(f"== done in {wall:.1f} s")
    return 0


def _failed_path(out: Path, spec: CaseSpec) -> Path:
    d = out / spec.name
    d.mkdir(parents=True, exist_ok=True)
    return d / ".failed"


# --------------------------------------------------------------------------------------------------
# progress and ETA

def eta_seconds(pending_weights: Sequence[float | None],
                running: Sequence[tuple[float | None, float] | tuple[float | None, float, float | None]],
                finished: Sequence[tuple[float | None, float]], jobs: int) -> float | None:
    """Remaining wall time: seconds per unit of weight (particles x t_end / dt) measured on the finished
    cases, times the weight still to run, over the parallel jobs. ``running`` holds (weight, elapsed) or
    (weight, elapsed, remaining): a running case whose remaining time is known from its engine progress
    (:func:`case_progress`) counts with that; before any case has finished, the running cases' projected
    totals (elapsed + remaining) give the rate. An unknown weight counts as the mean known one. None
    when there is nothing to measure the rate on."""
    run3 = [(r[0], r[1], r[2] if len(r) > 2 else None) for r in running]
    known = [(w, s) for w, s in finished if w and w > 0 and s > 0]
    if not known:
        known = [(w, el + rem) for w, el, rem in run3 if w and w > 0 and rem is not None and el + rem > 0]
    if not known:
        return None
    rate = sum(s for _, s in known) / sum(w for w, _ in known)
    all_w = [w for w in list(pending_weights) + [r[0] for r in run3] + [w for w, _ in finished] if w]
    mean_w = sum(all_w) / len(all_w) if all_w else 0.0
    left = sum((w or mean_w) * rate for w in pending_weights)
    left += sum(rem if rem is not None else max(0.0, (w or mean_w) * rate - el) for w, el, rem in run3)
    return left / max(1, jobs)


def fmt_s(s: float | None) -> str:
    if s is None:
        return "?"
    if s < 120:
        return f"{s:.0f} s"
    if s < 7200:
        return f"{s / 60:.1f} min"
    return f"{s / 3600:.1f} h"


@dataclass(frozen=True)
class CaseProgress:
    """A running case's engine progress, from the last complete row of its growing out/log.csv."""

    t: float          # simulated time reached [s]
    t_end: float      # the case's end time (case.json config.run.t_end) [s]
    wall_s: float     # engine wall time at that row [s]

    @property
    def fraction(self) -> float:
        return min(1.0, max(0.0, self.t / self.t_end)) if self.t_end > 0 else 0.0

    @property
    def remaining_s(self) -> float | None:
        """Engine time left at the rate so far (wall_s / t); None before the first step."""
        if self.t <= 0 or self.wall_s <= 0:
            return None
        return max(0.0, self.wall_s * (self.t_end - self.t) / self.t)


def _log_row(path: Path) -> dict[str, float] | None:
    """The last complete row of a log.csv as {column: value} (header from its first line)."""
    try:
        with open(path, "rb") as f:
            header = f.readline().decode(errors="replace").strip().split(",")
            f.seek(0, 2)
            size = f.tell()
            f.seek(max(0, size - 4096))
            tail = f.read().decode(errors="replace")
    except OSError:
        return None
    lines = tail.split("\n")[:-1]          # a last line without its newline may be half-written
    for line in reversed(lines):
        vals = line.strip().split(",")
        if len(vals) != len(header) or vals == header:
            continue
        try:
            return {k: float(v) for k, v in zip(header, vals)}
        except ValueError:
            continue
    return None


def case_progress(case_dir: Path) -> CaseProgress | None:
    """Progress of the engine in CASE_DIR from out/log.csv and case.json; None before there is any."""
    row = _log_row(case_dir / "out" / "log.csv")
    if row is None or "time" not in row:
        return None
    try:
        doc = json.loads((case_dir / "case.json").read_text(encoding="utf-8"))
        t_end = float(doc["config"]["run"]["t_end"])
    except (OSError, json.JSONDecodeError, KeyError, TypeError, ValueError):
        return None
    return CaseProgress(t=row["time"], t_end=t_end, wall_s=row.get("wall_s", 0.0))


def engine_progress(case_dir: Path) -> str:
    """'t = 12.4/40 s (31%), engine ETA 11.3 min' for a running case, '' before the engine has written."""
    p = case_progress(case_dir)
    if p is None:
        return ""
    return f"t = {p.t:.4g}/{p.t_end:g} s ({100 * p.fraction:.0f}%), engine ETA {fmt_s(p.remaining_s)}"


def progress_report(out: Path, running: Sequence[tuple[int, CaseSpec, float]], pending: Sequence[CaseSpec],
                    finished: Sequence[tuple[float | None, float]], jobs: int, total: int,
                    now: float) -> list[str]:
    """The periodic progress lines: one per running case (k, spec, start time) and the campaign's ETA."""
    lines, run_eta = [], []
    for k, spec, start in running:
        el = now - start
        p = case_progress(out / spec.name)
        lines.append(f"  [{k}/{total}] {spec.name} running {fmt_s(el)}"
                     + (f": {engine_progress(out / spec.name)}" if p else ""))
        run_eta.append((spec.weight, el, p.remaining_s if p else None))
    eta = eta_seconds([s.weight for s in pending], run_eta, finished, jobs)
    lines.append(f"  campaign: {total - len(pending) - len(running)} of {total} finished, {len(running)} running, "
                 f"{len(pending)} waiting; ETA {fmt_s(eta)}")
    return lines


# --------------------------------------------------------------------------------------------------
# local runner

@dataclass
class Running:
    spec: CaseSpec
    proc: subprocess.Popen
    slot: int
    start: float


def run_local(out: Path, m: Manifest, jobs: int, gpus: Sequence[Gpu], progress_every: float) -> list[str]:
    """Run every case not done, ``jobs`` at a time (each on its own GPU when there are GPUs);
    returns the names of the cases that failed."""
    total = len(m.cases)
    todo: list[tuple[int, CaseSpec]] = []
    finished: list[tuple[float | None, float]] = []
    failed: list[str] = []
    for k, spec in enumerate(m.cases, 1):
        rec = done_record(out / spec.name)
        if is_done(out / spec.name, spec):
            print(f"[{k}/{total}] {spec.name} ... skipped (done in {rec.get('wall_s', '?')} s)", flush=True)
            if rec.get("wall_s"):
                finished.append((spec.weight, float(rec["wall_s"])))
        else:
            if rec is not None:
                print(f"[{k}/{total}] {spec.name}: settings changed since it was done: rerun", flush=True)
            todo.append((k, spec))
    free = list(range(jobs))
    running: dict[int, tuple[int, Running]] = {}
    me = [sys.executable, str(Path(__file__).resolve()), "task", str(out)]
    last_report = time.time()
    try:
        while todo or running:
            while todo and free:
                k, spec = todo.pop(0)
                slot = free.pop(0)
                env = dict(os.environ)
                where = "cpu"
                if gpus and m.backend in ("auto", "cuda"):
                    g = gpus[slot % len(gpus)]
                    env["CUDA_VISIBLE_DEVICES"] = str(g.index)
                    where = f"GPU {g.index}"
                with open(out / "logs" / f"{spec.name}.task.out", "w", encoding="utf-8") as task_out:
                    proc = subprocess.Popen(me + [spec.name], env=env, stdout=task_out,
                                            stderr=subprocess.STDOUT)
                running[proc.pid] = (k, Running(spec, proc, slot, time.time()))
                print(f"[{k}/{total}] {spec.name} ... started ({where})", flush=True)
            time.sleep(0.2)
            for pid, (k, r) in list(running.items()):
                rc = r.proc.poll()
                if rc is None:
                    continue
                del running[pid]
                free.append(r.slot)
                free.sort()
                el = time.time() - r.start
                now_running = [(x.spec.weight, time.time() - x.start,
                                getattr(case_progress(out / x.spec.name), "remaining_s", None))
                               for _, x in running.values()]
                if rc == 0 and (out / r.spec.name / ".done").exists():
                    finished.append((r.spec.weight, el))
                    eta = eta_seconds([s.weight for _, s in todo], now_running, finished, jobs)
                    print(f"[{k}/{total}] {r.spec.name} ... done in {el:.1f} s; ETA {fmt_s(eta)}", flush=True)
                else:
                    failed.append(r.spec.name)
                    if not (out / r.spec.name / ".failed").exists():  # the task itself crashed
                        (out / r.spec.name).mkdir(parents=True, exist_ok=True)
                        write_json_atomic(out / r.spec.name / ".failed", {
                            "format": DONE_FORMAT, "case": r.spec.name, "status": "failed", "step": "task",
                            "rc": rc, "reason": last_lines(out / "logs" / f"{r.spec.name}.task.out", 6),
                            "wall_s": round(el, 3), "xml": r.spec.xml, "overrides": list(r.spec.overrides)})
                    why = failure_reason(out / r.spec.name)
                    eta = eta_seconds([s.weight for _, s in todo], now_running, finished, jobs)
                    print(f"[{k}/{total}] {r.spec.name} ... FAILED after {el:.1f} s ({why}); "
                          f"log {out / 'logs' / (r.spec.name + '.log')}; ETA {fmt_s(eta)}", flush=True)
            if progress_every > 0 and running and time.time() - last_report >= progress_every:
                last_report = time.time()
                lines = progress_report(out, [(k, r.spec, r.start) for k, r in running.values()],
                                        [s for _, s in todo], finished, jobs, total, time.time())
                print("\n".join(lines), flush=True)
    except KeyboardInterrupt:
        for _, r in running.values():
            r.proc.send_signal(signal.SIGTERM)
        for _, r in running.values():
            with contextlib.suppress(subprocess.TimeoutExpired):
                r.proc.wait(timeout=10)
        raise
    return failed


def failure_reason(case_dir: Path) -> str:
    try:
        rec = json.loads((case_dir / ".failed").read_text(encoding="utf-8"))
        return f"{rec.get('step')} exit {rec.get('rc')}"
    except (OSError, json.JSONDecodeError):
        return "no .failed record"


# --------------------------------------------------------------------------------------------------
# Slurm

@dataclass(frozen=True)
class SlurmOptions:
    partition: str | None = None
    time_limit: str = "04:00:00"
    gres_gpu: bool = False
    cpus_per_task: int = 1
    mem: str | None = None
    job_name: str = "wcf-campaign"
    extra: tuple[str, ...] = ()
    max_parallel: int | None = None


def sbatch_script(out: Path, indices: Sequence[int], opts: SlurmOptions, python: str) -> str:
    """The job array: one task per case index, each running ``campaign.py task OUT INDEX``."""
    arr = ",".join(str(i) for i in indices)
    if opts.max_parallel:
        arr += f"%{opts.max_parallel}"
    lines = ["#!/bin/bash", f"#SBATCH --job-name={opts.job_name}", f"#SBATCH --array={arr}",
             f"#SBATCH --output={out / 'logs' / 'slurm-%A_%a.out'}", f"#SBATCH --time={opts.time_limit}",
             f"#SBATCH --cpus-per-task={opts.cpus_per_task}", "#SBATCH --ntasks=1"]
    if opts.partition:
        lines.append(f"#SBATCH --partition={opts.partition}")
    if opts.gres_gpu:
        lines.append("#SBATCH --gres=gpu:1")
    if opts.mem:
        lines.append(f"#SBATCH --mem={opts.mem}")
    lines += [f"#SBATCH {e}" for e in opts.extra]
    lines += ["# written by scripts/campaign; one array task per case of campaign.json (index = position)",
              "set -euo pipefail",
              f"exec {shlex.quote(python)} {shlex.quote(str(Path(__file__).resolve()))} task "
              f"{shlex.quote(str(out))} \"$SLURM_ARRAY_TASK_ID\""]
    return "\n".join(lines) + "\n"


def submit(script: Path) -> str:
    exe = shutil.which("sbatch")
    if not exe:
        raise CampaignError("--slurm: sbatch not found (is Slurm installed? scripts/slurm-local-setup makes a local one)")
    r = subprocess.run([exe, "--parsable", str(script)], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise CampaignError(f"sbatch {script} failed (exit {r.returncode}): {r.stderr.strip()}")
    return r.stdout.strip().split(";")[0]


def wait_for_job(job: str, timeout: float | None, poll: float = 2.0) -> bool:
    """Poll squeue until the array has left the queue; False on timeout."""
    deadline = None if timeout is None else time.time() + timeout
    last = ""
    while True:
        r = subprocess.run(["squeue", "-h", "-j", job, "-o", "%i %T"], capture_output=True, text=True, timeout=60)
        lines = [l for l in r.stdout.splitlines() if l.strip()]
        if r.returncode == 0 and not lines:
            return True
        state = f"{len(lines)} task(s) queued or running" if r.returncode == 0 else r.stderr.strip()
        if state != last:
            print(f"slurm job {job}: {state}", flush=True)
            last = state
        if r.returncode != 0 and "Invalid job id" in r.stderr:
            return True   # already purged from the controller
        if deadline is not None and time.time() > deadline:
            return False
        time.sleep(poll)


# --------------------------------------------------------------------------------------------------
# summary

def read_rmse(path: Path) -> list[dict]:
    """compare/rmse.csv (columns quantity,this_code,paper,ratio) as a list of rows."""
    import csv
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    need = {"quantity", "this_code", "paper", "ratio"}
    if rows and not need <= set(rows[0]):
        raise CampaignError(f"{path}: columns {sorted(rows[0])}, expected {sorted(need)}")
    return rows


def _num(s: object) -> float:
    try:
        return float(s)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan


def summary_rows(out: Path, m: Manifest) -> list[dict]:
    """One row per case and RMSE quantity; a case without RMSE (current only, failed, not run) gets one
    row with an empty quantity."""
    rows: list[dict] = []
    for spec in m.cases:
        d = out / spec.name
        rec = done_record(d) if is_done(d, spec) else None
        if rec:
            status = "done"
        elif (d / ".failed").exists():
            with contextlib.suppress(OSError, json.JSONDecodeError):
                rec = json.loads((d / ".failed").read_text(encoding="utf-8"))
            status = "failed" + (f" ({rec.get('step')})" if rec else "")
        else:
            status = "not run"
        base = {"case": spec.name, "status": status,
                "wall_s": _num(rec.get("wall_s")) if rec else math.nan,
                "particles": rec.get("particles", "") if rec else "",
                "backend": rec.get("backend", "") if rec else "", "card": rec.get("card", "") if rec else ""}
        rmse = d / "compare" / "rmse.csv"
        q_rows = read_rmse(rmse) if status == "done" and rmse.exists() else []
        if not q_rows:
            rows.append(base | {"quantity": "", "this_code": math.nan, "paper": math.nan, "ratio": math.nan})
        for q in q_rows:
            rows.append(base | {"quantity": q["quantity"], "this_code": _num(q["this_code"]),
                                "paper": _num(q["paper"]), "ratio": _num(q["ratio"])})
    return rows


def _cell(v: object, fmt: str = "{:.4g}") -> str:
    if isinstance(v, float):
        return "" if math.isnan(v) else fmt.format(v)
    return str(v)


def write_summary(out: Path, m: Manifest) -> list[dict]:
    """OUT/summary.csv, OUT/summary.md and (with any RMSE) OUT/summary.png."""
    import csv
    rows = summary_rows(out, m)
    tmp = out / "summary.csv.tmp"
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=SUMMARY_COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: _cell(r[k], "{:.6g}") for k in SUMMARY_COLUMNS})
    os.replace(tmp, out / "summary.csv")
    n_done = sum(1 for s in m.cases if is_done(out / s.name, s))
    md = [f"# Campaign summary: {out}", "",
          f"{n_done} of {len(m.cases)} cases done; backend requested: {m.backend}; RMSE by Eqs. 33-35 "
          "(postproc compare); ratio = this code / paper; current_err (current-only cases) = max over heights of "
          "|mean u - U_c| / |U_s|. The paper's figures: figures/.", "",
          "| case | quantity | this code | paper | ratio | status | wall time [s] | particles | backend | card |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append("| " + " | ".join([r["case"], r["quantity"], _cell(r["this_code"]), _cell(r["paper"]),
                                      _cell(r["ratio"], "{:.2f}"), r["status"], _cell(r["wall_s"], "{:.1f}"),
                                      str(r["particles"]), r["backend"], r["card"]]) + " |")
    (out / "summary.md").write_text("\n".join(md) + "\n", encoding="utf-8")
    plot_summary(out / "summary.png", rows)
    return rows


def make_figures(out: Path, m: Manifest) -> bool:
    """The paper's figures from the cases' compare CSVs: ``postproc figures OUT --out OUT/figures``
    (output in OUT/logs/figures.log; docs/postproc.md "Figures"). Prints which were made; False when
    the command failed."""
    pp = Path(m.bin_dir) / "postproc"
    log = out / "logs" / "figures.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    argv = [str(pp), "figures", str(out), "--out", str(out / "figures")]
    try:
        r = subprocess.run(argv, capture_output=True, text=True, timeout=3600)
    except (OSError, subprocess.TimeoutExpired) as e:
        log.write_text(f"== {shlex.join(argv)}\n{e}\n", encoding="utf-8")
        print(f"campaign: error: figures: cannot run {pp}: {e}", file=sys.stderr)
        return False
    log.write_text(f"== {shlex.join(argv)}\n{r.stdout}{r.stderr}== exit {r.returncode}\n", encoding="utf-8")
    if r.returncode != 0:
        print(f"campaign: error: figures failed (exit {r.returncode}): {last_lines(log, 3)}", file=sys.stderr)
        return False
    made = [l.split(":", 1)[0] for l in r.stdout.splitlines() if ": wrote " in l]
    print(f"campaign: figures {', '.join(made) if made else '(none: no paper case has its data)'} "
          f"in {out / 'figures'}; skipped ones and why: {log}", flush=True)
    return True


def plot_summary(path: Path, rows: Sequence[dict]) -> bool:
    """Bars of this code's RMSE over the paper's, per case and quantity; False when there is none."""
    pts = [r for r in rows if r["quantity"] and not math.isnan(r["ratio"])]
    if not pts:
        path.unlink(missing_ok=True)
        return False
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cases = list(dict.fromkeys(r["case"] for r in pts))
    quants = list(dict.fromkeys(r["quantity"] for r in pts))
    fig, ax = plt.subplots(figsize=(max(6.0, 0.6 * len(cases) * len(quants)), 4.0))
    wbar = 0.8 / len(quants)
    for j, q in enumerate(quants):
        xs = [i + j * wbar for i, c in enumerate(cases) for r in pts if r["case"] == c and r["quantity"] == q]
        ys = [r["ratio"] for c in cases for r in pts if r["case"] == c and r["quantity"] == q]
        ax.bar(xs, ys, width=wbar, label=q)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks([i + 0.4 - wbar / 2 for i in range(len(cases))], cases, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("RMSE this code / paper")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


# --------------------------------------------------------------------------------------------------
# command line

def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="campaign",
        description="Run the paper's cases (cases/paper/*.xml) end to end: gencase -> engine -> postproc "
                    "gauges/plot/compare/vtk -> OUT/summary.csv and .md, OUT/figures/figNN.png. Resumable: a case with OUT/NAME/.done "
                    "is skipped; a failed case gets OUT/NAME/.failed and the others go on. See docs/campaign.md.",
        epilog="Internal: 'campaign task OUT NAME|INDEX' runs one case of OUT/campaign.json (what each local "
               "worker and each Slurm array task runs); 'campaign summary OUT' rebuilds the summary.\n"
               "Exit status: 0 all cases done, 1 a case failed (or a Slurm wait timed out), 2 bad usage.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dp", type=float, help="particle spacing for every case (--set particles.dp=DP)")
    p.add_argument("--t-end", type=float, help="simulated time for every case (--set run.t_end=T)")
    p.add_argument("--cases", default=None,
                   help="comma-separated case names from cases/paper (a prefix such as test04 selects "
                        "test04a and test04b), or 'all' (the default, unless --case-files is given)")
    p.add_argument("--case-files", nargs="+", metavar="XML",
                   help="case files to run (besides the --cases chosen, if --cases is given)")
    p.add_argument("--out", default="campaign-output", help="campaign directory (default campaign-output)")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="[CASE:]NAME=VALUE",
                   help="gencase override for every case, or with CASE: for that case only (repeatable)")
    p.add_argument("--backend", choices=["auto", "cpu", "cuda"], default="auto",
                   help="engine backend; auto = cuda when nvidia-smi -L lists a GPU, else cpu (default)")
    p.add_argument("--jobs", type=int, help="cases run at once (default: one per GPU; 1 on the CPU)")
    p.add_argument("--threads", type=int, help="engine --threads per case (default: all cores / jobs on the "
                                               "CPU; SLURM_CPUS_PER_TASK under Slurm)")
    p.add_argument("--no-vtk", action="store_true", help="skip the ParaView VTK series (postproc vtk)")
    p.add_argument("--progress-every", type=float, default=60.0, metavar="S",
                   help="every S seconds print each running case's simulated time / t_end, %% and engine "
                        "ETA (from its out/log.csv) and the campaign's ETA (0: never; default 60)")
    p.add_argument("--dry-run", action="store_true",
                   help="write the manifest (and with --slurm the sbatch script), print the plan, run nothing")
    s = p.add_argument_group("Slurm (defaults from WCF_SLURM_PARTITION, WCF_SLURM_TIME, WCF_SLURM_GRES_GPU=1, "
                             "WCF_SLURM_CPUS, WCF_SLURM_MEM)")
    s.add_argument("--slurm", action="store_true", help="submit one array task per case with sbatch")
    s.add_argument("--wait", action="store_true", help="with --slurm: wait for the array, then write the summary")
    s.add_argument("--wait-timeout", type=float, metavar="S", help="with --wait: give up after S seconds")
    s.add_argument("--partition", default=os.environ.get("WCF_SLURM_PARTITION"))
    s.add_argument("--time-limit", default=os.environ.get("WCF_SLURM_TIME", "04:00:00"), help="per task")
    s.add_argument("--gres-gpu", action="store_true", default=os.environ.get("WCF_SLURM_GRES_GPU") == "1",
                   help="request --gres=gpu:1 per task (implied by --backend cuda)")
    s.add_argument("--cpus-per-task", type=int, default=int(os.environ.get("WCF_SLURM_CPUS", "1")))
    s.add_argument("--mem", default=os.environ.get("WCF_SLURM_MEM"), help="per task, e.g. 8G")
    s.add_argument("--sbatch-arg", action="append", default=[], metavar="ARG",
                   help="extra sbatch option written as an #SBATCH line, e.g. --sbatch-arg=--account=proj")
    return p


def make_manifest(args: argparse.Namespace, out: Path) -> Manifest:
    files = select_cases(args.cases or "all", paper_cases()) if args.cases or not args.case_files else []
    for f in args.case_files or []:
        p = Path(f).resolve()
        if not p.is_file():
            raise CampaignError(f"--case-files: {f}: no such file")
        if p not in files:
            files.append(p)
    stems = [p.stem for p in files]
    dup = {s for s in stems if stems.count(s) > 1}
    if dup:
        raise CampaignError(f"two case files named {', '.join(sorted(dup))} (case names must differ)")
    names = [p.stem for p in files]
    common, per_case = split_overrides(args.sets, names)
    cases = []
    for p in files:
        ov = case_overrides(args.dp, args.t_end, common, per_case.get(p.stem, []))
        cases.append(CaseSpec(p.stem, str(p), ov, estimate_weight(str(p), ov)))
    engine = os.environ.get("WCF_ENGINE", str(ROOT / "build" / "engine" / "wcf-engine"))
    if not Path(engine).is_file():
        raise CampaignError(f"engine {engine} not found (make engine, or set WCF_ENGINE)")
    bin_dir = Path(sys.executable).parent
    if not (bin_dir / "gencase").exists():
        bin_dir = ROOT / ".venv" / "bin"
    return Manifest(cases=cases, backend=args.backend, threads=args.threads, vtk=not args.no_vtk,
                    engine=str(Path(engine).resolve()), bin_dir=str(bin_dir))


def cmd_campaign(args: argparse.Namespace) -> int:
    out = Path(args.out).resolve()
    if args.jobs is not None and args.jobs < 1:
        raise CampaignError("--jobs must be at least 1")
    m = make_manifest(args, out)
    gpus = list_gpus() if not args.slurm else []
    backend = resolve_backend(args.backend, gpus)
    if backend == "cuda" and not args.slurm and not gpus:
        print("campaign: warning: --backend cuda but nvidia-smi -L lists no GPU", file=sys.stderr)
    jobs = args.jobs or (max(1, len(gpus)) if backend == "cuda" else 1)
    if backend == "cpu" and m.threads is None and jobs > 1 and not args.slurm:
        m.threads = max(1, (os.cpu_count() or 1) // jobs)
    out.mkdir(parents=True, exist_ok=True)
    (out / "logs").mkdir(exist_ok=True)
    write_json_atomic(out / "campaign.json", json.loads(m.to_json()))
    print(f"campaign: {len(m.cases)} cases in {out}; backend {args.backend}"
          + (f" -> {backend}" if not args.slurm else "") + (f", {jobs} at a time" if not args.slurm else "")
          + (f" on {', '.join(f'GPU {g.index} ({g.name})' for g in gpus)}" if gpus and backend == "cuda" else ""),
          flush=True)
    if args.dry_run:
        for c in m.cases:
            print(f"  {c.name}: {c.xml} {' '.join('--set ' + o for o in c.overrides)}")
    if args.slurm:
        return slurm_campaign(args, out, m)
    if args.dry_run:
        return 0
    t0 = time.time()
    failed = run_local(out, m, jobs, gpus if backend == "cuda" else [], args.progress_every)
    write_summary(out, m)
    figures_ok = make_figures(out, m)
    print(f"campaign: finished in {time.time() - t0:.1f} s: {len(m.cases) - len(failed)} done, "
          f"{len(failed)} failed{' (' + ', '.join(failed) + ')' if failed else ''}; summary {out / 'summary.md'}")
    print((out / "summary.md").read_text(encoding="utf-8"))
    return 1 if failed or not figures_ok else 0


def slurm_campaign(args: argparse.Namespace, out: Path, m: Manifest) -> int:
    todo = [i for i, c in enumerate(m.cases) if not is_done(out / c.name, c)]
    for i, c in enumerate(m.cases):
        if i not in todo:
            print(f"[{i + 1}/{len(m.cases)}] {c.name} ... skipped (done)")
    opts = SlurmOptions(partition=args.partition, time_limit=args.time_limit,
                        gres_gpu=args.gres_gpu or args.backend == "cuda", cpus_per_task=args.cpus_per_task,
                        mem=args.mem, extra=tuple(args.sbatch_arg), max_parallel=args.jobs)
    (out / "slurm").mkdir(exist_ok=True)
    if not todo:
        write_summary(out, m)
        print(f"campaign: every case is done; summary {out / 'summary.md'}")
        return 0
    script = out / "slurm" / "campaign.sbatch"
    script.write_text(sbatch_script(out, todo, opts, sys.executable), encoding="utf-8")
    if args.dry_run:
        print(f"campaign: wrote {script} (not submitted: --dry-run)")
        return 0
    job = submit(script)
    (out / "slurm" / "jobid").write_text(job + "\n", encoding="utf-8")
    print(f"campaign: submitted {script} as job {job} ({len(todo)} array tasks); "
          f"logs {out / 'logs'}; 'scripts/campaign summary {out}' builds the summary", flush=True)
    if not args.wait:
        return 0
    t0 = time.time()
    if not wait_for_job(job, args.wait_timeout):
        print(f"campaign: error: job {job} still queued or running after {args.wait_timeout} s", file=sys.stderr)
        write_summary(out, m)
        return 1
    rows = write_summary(out, m)
    figures_ok = make_figures(out, m)
    bad = sorted({r["case"] for r in rows if r["status"] != "done"})
    print(f"campaign: job {job} finished after {time.time() - t0:.1f} s: {len(m.cases) - len(bad)} done, "
          f"{len(bad)} not done{' (' + ', '.join(bad) + ')' if bad else ''}; summary {out / 'summary.md'}")
    print((out / "summary.md").read_text(encoding="utf-8"))
    return 1 if bad or not figures_ok else 0


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        if argv and argv[0] == "task":
            if len(argv) != 3:
                print("usage: campaign task OUT NAME|INDEX", file=sys.stderr)
                return 2
            return run_task(Path(argv[1]).resolve(), argv[2])
        if argv and argv[0] == "summary":
            if len(argv) != 2:
                print("usage: campaign summary OUT", file=sys.stderr)
                return 2
            out = Path(argv[1]).resolve()
            m = Manifest.load(out)
            rows = write_summary(out, m)
            figures_ok = make_figures(out, m)
            print((out / "summary.md").read_text(encoding="utf-8"))
            return 0 if figures_ok and all(r["status"] == "done" for r in rows) else 1
        return cmd_campaign(build_parser().parse_args(argv))
    except CampaignError as e:
        print(f"campaign: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("campaign: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
