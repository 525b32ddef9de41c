"""scripts/campaign run locally: end to end on tiny cases, resuming, failures, the summary, the ETA,
case selection, the GPU dispatch (one case per GPU) and the sbatch script."""
from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
import textwrap
from pathlib import Path

import pytest

from campaign_testlib import ROOT, TINY, campaign, done, read_summary, run_campaign
from postproc import list_snapshots, read_snapshot

WAVE = "regular_linear_wave"
# a flume wave case at d/dp = 11 over 0.2 s (5 snapshots): real gencase/engine/postproc compare. (A paper
# case cannot be compared over so short a run: its theory is still zero at the gauge.)
WAVE_ARGS = ["--case-files", str(ROOT / "cases" / f"{WAVE}.xml"), "--set", f"{WAVE}:particles.dp=0.06",
             "--set", f"{WAVE}:run.t_end=0.2"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess]:
    out = tmp_path_factory.mktemp("campaign") / "run"
    r = run_campaign(*TINY[:3], *WAVE_ARGS[1:], *TINY[3:], "--out", str(out))
    return out, r


def test_tiny_campaign_end_to_end(tiny):
    out, r = tiny
    assert r.returncode == 0, r.stdout + r.stderr
    names = ["still_water", "dam_break", WAVE]
    for k, name in enumerate(names, 1):
        assert re.search(rf"^\[{k}/3\] {name} \.\.\. done in [\d.]+ s; ETA \S+", r.stdout, re.M), r.stdout
        rec = done(out, name)
        assert rec["status"] == "done" and rec["backend"] == "cpu"
        # particles: the count of the particle file gencase wrote
        assert rec["particles"] == read_snapshot(out / name / "particles.bin").n > 0
        assert rec["wall_s"] > 0 and rec["engine_s"] > 0
        log = (out / "logs" / f"{name}.log").read_text()
        for step in ("gencase", "engine", "gauges", "plot", "vtk"):
            assert re.search(rf"^== {step}: exit 0 after", log, re.M), (step, log)
        snaps = list_snapshots(out / name)
        assert len(snaps) >= 2
        last = (out / name / "out" / "log.csv").read_text().strip().splitlines()[-1]
        assert float(last.split(",")[0]) == pytest.approx(rec["t_end"], abs=1e-6)   # the engine reached t_end
        assert read_snapshot(snaps[-1]).time <= rec["t_end"] + 1e-9
        pvd = (out / name / "vtk" / "particles.pvd").read_text()
        assert pvd.count("<DataSet") == len(snaps)
        assert (out / name / "gauges.png").stat().st_size > 0
        assert not (out / name / ".failed").exists()
    assert done(out, WAVE)["t_end"] == pytest.approx(0.2) and done(out, "dam_break")["t_end"] == pytest.approx(0.05)
    assert "== compare: exit 0" in (out / "logs" / f"{WAVE}.log").read_text()
    assert "== compare:" not in (out / "logs" / "still_water.log").read_text()  # no waves: no compare


def test_summary_collects_rmse_and_runs(tiny):
    out, _ = tiny
    rows = read_summary(out)
    assert list(rows[0]) == campaign.SUMMARY_COLUMNS
    wave = [r for r in rows if r["case"] == WAVE]
    rmse = {row["quantity"]: row for row in
            __import__("csv").DictReader(open(out / WAVE / "compare" / "rmse.csv"))}
    assert {r["quantity"] for r in wave} == set(rmse) and "rmse_eta" in rmse
    # a regular wave on still water is also measured against the stream-function wave
    assert "rmse_eta_stream_function" in rmse
    # and with its mean level taken out (a diagnostic: never above Eq. 33's own value)
    assert 0 <= float(rmse["rmse_eta_level_removed"]["this_code"]) <= float(rmse["rmse_eta"]["this_code"])
    for r in wave:
        src = rmse[r["quantity"]]
        assert float(r["this_code"]) == pytest.approx(float(src["this_code"]), rel=1e-4)
        assert r["paper"] == src["paper"] == "" and r["ratio"] == ""  # not a paper case: no paper value
    tanks = [r for r in rows if r["case"] in ("still_water", "dam_break")]
    assert len(tanks) == 2 and all(r["quantity"] == "" and r["ratio"] == "" for r in tanks)
    for r in rows:
        assert r["status"] == "done" and r["backend"] == "cpu" and r["card"]
        assert float(r["wall_s"]) == pytest.approx(done(out, r["case"])["wall_s"], rel=1e-3)
        assert int(r["particles"]) == done(out, r["case"])["particles"]
    md = (out / "summary.md").read_text()
    assert "| case | quantity | this code | paper | ratio | status | wall time [s] | particles | backend | card |" in md
    assert md.count(f"| {WAVE} | rmse_eta |") == 1
    assert not (out / "summary.png").exists()   # the figure shows ratios to the paper: none here


def test_a_case_with_probes_has_its_series_from_them(tmp_path):
    """run.probe_dt > 0: the gauges step converts out/probes.csv (postproc gauges --probes) and compare
    reads its eta and velocity series from the probes; the snapshots (every 0.1 s here) are then
    needed only for what the probes do not give."""
    out = tmp_path / "run"
    r = run_campaign(*WAVE_ARGS, "--set", f"{WAVE}:run.probe_dt=0.05", "--set", f"{WAVE}:run.dt_out=0.1",
                     "--no-vtk", "--out", str(out))
    assert r.returncode == 0, r.stdout + r.stderr
    log = (out / "logs" / f"{WAVE}.log").read_text()
    assert re.search(r"^== gauges: .*postproc gauges \S+ --probes$", log, re.M), log
    assert len((out / WAVE / "gauges.csv").read_text().strip().splitlines()) == 1 + 5   # t = 0, 0.05 .. 0.2
    assert len(list_snapshots(out / WAVE)) == 3
    meta = json.loads((out / WAVE / "compare" / "meta.json").read_text())
    assert meta["series_source"] == "probes"


def test_resume_skips_done_and_reruns_a_deleted_marker(tiny, tmp_path):
    src, _ = tiny
    out = tmp_path / "run"
    shutil.copytree(src, out)
    stamps = {n: (out / n / ".done").stat().st_mtime_ns for n in ("still_water", "dam_break")}
    r = run_campaign(*TINY, "--out", str(out))
    assert r.returncode == 0, r.stdout + r.stderr
    assert re.search(r"^\[1/2\] still_water \.\.\. skipped", r.stdout, re.M), r.stdout
    assert re.search(r"^\[2/2\] dam_break \.\.\. skipped", r.stdout, re.M), r.stdout
    assert "started" not in r.stdout
    assert {n: (out / n / ".done").stat().st_mtime_ns for n in stamps} == stamps
    (out / "dam_break" / ".done").unlink()
    r = run_campaign(*TINY, "--out", str(out))
    assert r.returncode == 0, r.stdout + r.stderr
    assert re.search(r"^\[1/2\] still_water \.\.\. skipped", r.stdout, re.M)
    assert re.search(r"^\[2/2\] dam_break \.\.\. done in", r.stdout, re.M), r.stdout
    assert (out / "still_water" / ".done").stat().st_mtime_ns == stamps["still_water"]
    assert (out / "dam_break" / ".done").exists()
    assert {r["status"] for r in read_summary(out)} == {"done"}


def test_changed_setting_reruns_the_case(tmp_path):
    spec = campaign.CaseSpec("c", "/x/c.xml", ("particles.dp=0.1",))
    d = tmp_path / "c"
    d.mkdir()
    (d / ".done").write_text(json.dumps({"xml": "/x/c.xml", "overrides": ["particles.dp=0.1"]}))
    assert campaign.is_done(d, spec)
    assert not campaign.is_done(d, campaign.CaseSpec("c", "/x/c.xml", ("particles.dp=0.05",)))
    (d / ".done").write_text("{trunc")
    assert not campaign.is_done(d, spec)


def test_failing_case_is_reported_and_the_others_complete(tmp_path):
    out = tmp_path / "run"
    r = run_campaign(*TINY, "--no-vtk", "--set", "still_water:particles.dp=-1", "--out", str(out))
    assert r.returncode == 1, r.stdout + r.stderr
    assert re.search(r"^\[1/2\] still_water \.\.\. FAILED after [\d.]+ s \(gencase exit 1\)", r.stdout, re.M), r.stdout
    assert re.search(r"^\[2/2\] dam_break \.\.\. done in", r.stdout, re.M), r.stdout
    failed = json.loads((out / "still_water" / ".failed").read_text())
    assert failed["step"] == "gencase" and failed["rc"] == 1
    assert "dp" in failed["reason"]          # gencase's own message, from the log
    assert not (out / "still_water" / ".done").exists()
    assert done(out, "dam_break")["status"] == "done"
    rows = {r["case"]: r for r in read_summary(out)}
    assert rows["still_water"]["status"] == "failed (gencase)" and rows["dam_break"]["status"] == "done"
    assert "1 failed (still_water)" in r.stdout
    # fixed and run again: the failed case reruns, the finished one is skipped
    r = run_campaign(*TINY, "--no-vtk", "--out", str(out))
    assert r.returncode == 0, r.stdout + r.stderr
    assert re.search(r"^\[1/2\] still_water \.\.\. done in", r.stdout, re.M)
    assert re.search(r"^\[2/2\] dam_break \.\.\. skipped", r.stdout, re.M)
    assert not (out / "still_water" / ".failed").exists()


def test_engine_failure_is_reported(tmp_path):
    """An engine that exits non-zero (here: 3, an instability) fails the case at the engine step."""
    fake = tmp_path / "engine"
    fake.write_text("#!/bin/sh\necho 'wcf-engine: error: instability at t = 0.01 s' >&2\nexit 3\n")
    fake.chmod(0o755)
    out = tmp_path / "run"
    r = run_campaign(*TINY, "--no-vtk", "--out", str(out), env={"WCF_ENGINE": str(fake)})
    assert r.returncode == 1
    for name in ("still_water", "dam_break"):
        f = json.loads((out / name / ".failed").read_text())
        assert f["step"] == "engine" and f["rc"] == 3 and "instability" in f["reason"]


def test_parallel_gpus_one_case_per_gpu(tmp_path):
    """--backend auto with two GPUs listed by nvidia-smi -L: both cases run at the same time, each with
    its own CUDA_VISIBLE_DEVICES and --backend cuda (a stand-in engine records that, then runs the CPU
    engine so that the whole pipeline still runs on this GPU-less machine)."""
    bindir = tmp_path / "bin"
    bindir.mkdir()
    (bindir / "nvidia-smi").write_text(textwrap.dedent("""\
        #!/bin/sh
        [ "$1" = "-L" ] || exit 1
        echo "GPU 0: NVIDIA Test Card A (UUID: GPU-0000)"
        echo "GPU 1: NVIDIA Test Card B (UUID: GPU-1111)"
        """))
    record = tmp_path / "record"
    real = os.environ.get("WCF_ENGINE", str(ROOT / "build" / "engine" / "wcf-engine"))
    (bindir / "engine").write_text(textwrap.dedent(f"""\
        #!/bin/bash
        echo "start $(date +%s.%N) cvd=$CUDA_VISIBLE_DEVICES args=$*" >> {record}
        sleep 2
        args=("${{@/cuda/cpu}}")
        "{real}" "${{args[@]}}"; rc=$?
        echo "end $(date +%s.%N)" >> {record}
        exit $rc
        """))
    for f in bindir.iterdir():
        f.chmod(0o755)
    out = tmp_path / "run"
    args = [a if a != "cpu" else "auto" for a in TINY]
    r = run_campaign(*args, "--no-vtk", "--out", str(out),
                     env={"PATH": f"{bindir}:{os.environ['PATH']}", "WCF_ENGINE": str(bindir / "engine")})
    assert r.returncode == 0, r.stdout + r.stderr
    assert "2 at a time on GPU 0 (NVIDIA Test Card A), GPU 1 (NVIDIA Test Card B)" in r.stdout
    starts = [l for l in record.read_text().splitlines() if l.startswith("start")]
    assert sorted(re.search(r"cvd=(\S*)", l).group(1) for l in starts) == ["0", "1"]
    assert all("--backend cuda" in l for l in starts)
    t = sorted(float(l.split()[1]) for l in record.read_text().splitlines())
    # two starts before the first end: the runs overlapped
    ends = [float(l.split()[1]) for l in record.read_text().splitlines() if l.startswith("end")]
    assert max(float(l.split()[1]) for l in starts) < min(ends), record.read_text()
    cards = {r["case"]: r["card"] for r in read_summary(out)}
    assert sorted(cards.values()) == ["NVIDIA Test Card A", "NVIDIA Test Card B"]
    assert {r["backend"] for r in read_summary(out)} == {"cuda"}
    assert t


def test_summary_of_fake_campaign(tmp_path):
    """The summary from .done/.failed markers and compare/rmse.csv alone (no runs)."""
    out = tmp_path
    m = campaign.Manifest(cases=[campaign.CaseSpec("a", "/x/a.xml", ()), campaign.CaseSpec("b", "/x/b.xml", ()),
                                 campaign.CaseSpec("c", "/x/c.xml", ())],
                          backend="cpu", threads=None, vtk=False, engine="/bin/true", bin_dir="/bin")
    (out / "campaign.json").write_text(m.to_json())
    (out / "a" / "compare").mkdir(parents=True)
    (out / "a" / ".done").write_text(json.dumps({"xml": "/x/a.xml", "overrides": [], "wall_s": 12.5,
                                                "particles": 100, "backend": "cuda", "card": "GPU X"}))
    (out / "a" / "compare" / "rmse.csv").write_text(
        "quantity,this_code,paper,ratio\nrmse_eta,0.05,0.1,0.5\nrmse_vx,0.3,0.2,1.5\n")
    (out / "b").mkdir()
    (out / "b" / ".failed").write_text(json.dumps({"step": "engine", "rc": 3, "wall_s": 1.0}))
    r = subprocess.run([str(ROOT / "scripts" / "campaign"), "summary", str(out)], capture_output=True, text=True)
    assert r.returncode == 1   # not every case is done
    rows = read_summary(out)
    assert [(x["case"], x["quantity"], x["status"]) for x in rows] == [
        ("a", "rmse_eta", "done"), ("a", "rmse_vx", "done"), ("b", "", "failed (engine)"), ("c", "", "not run")]
    assert float(rows[1]["ratio"]) == 1.5 and rows[0]["card"] == "GPU X" and rows[0]["wall_s"] == "12.5"
    assert "| a | rmse_vx | 0.3 | 0.2 | 1.50 | done | 12.5 | 100 | cuda | GPU X |" in (out / "summary.md").read_text()
    assert (out / "summary.png").stat().st_size > 0
    (out / "a" / "compare" / "rmse.csv").write_text("q,x\n1,2\n")
    with pytest.raises(campaign.CampaignError, match="rmse.csv: columns"):
        campaign.summary_rows(out, m)


def test_eta():
    # 10 s per 100 units measured; left: 200 units + an unknown one (mean weight 400/3) + 10 s - 4 s run
    eta = campaign.eta_seconds([200.0, None], [(100.0, 4.0)], [(100.0, 10.0)], jobs=1)
    assert eta == pytest.approx(20.0 + 400.0 / 3 / 10 + 6.0)
    assert campaign.eta_seconds([200.0, None], [(100.0, 4.0)], [(100.0, 10.0)], jobs=2) == pytest.approx(eta / 2)
    assert campaign.eta_seconds([100.0], [], [], jobs=1) is None
    assert campaign.eta_seconds([], [(100.0, 50.0)], [(100.0, 10.0)], jobs=1) == 0.0
    assert campaign.fmt_s(90) == "90 s" and campaign.fmt_s(600) == "10.0 min" and campaign.fmt_s(7200) == "2.0 h"


def test_case_selection_and_overrides():
    paper = campaign.paper_cases()
    assert len(paper) == 15
    assert [p.stem for p in campaign.select_cases("test04", paper)] == [
        "test04a_uniform_current_following", "test04b_uniform_current_opposing"]
    assert [p.stem for p in campaign.select_cases("test01,test12_focused_power_opposing", paper)] == [
        "test01_regular_wave", "test12_focused_power_opposing"]
    assert campaign.select_cases("all", paper) == paper
    with pytest.raises(campaign.CampaignError, match="no case 'test1'"):
        campaign.select_cases("test1", paper)     # not a prefix of test10..test12 (digit follows)
    common, own = campaign.split_overrides(["run.t_end=1", "a:particles.dp=0.05"], ["a", "b"])
    assert common == ["run.t_end=1"] and own == {"a": ["particles.dp=0.05"]}
    with pytest.raises(campaign.CampaignError, match="no case 'z'"):
        campaign.split_overrides(["z:run.t_end=1"], ["a"])
    with pytest.raises(campaign.CampaignError, match="NAME=VALUE"):
        campaign.split_overrides(["run.t_end"], ["a"])
    assert campaign.case_overrides(0.02, 60.0, ["x.y=1"], ["a.b=2"]) == (
        "particles.dp=0.02", "run.t_end=60", "x.y=1", "a.b=2")


def test_gpu_detection():
    gpus = campaign.parse_nvidia_smi_l(
        "GPU 0: NVIDIA H100 80GB HBM3 (UUID: GPU-abc)\nGPU 1: NVIDIA H100 80GB HBM3 (UUID: GPU-def)\n")
    assert gpus == [campaign.Gpu(0, "NVIDIA H100 80GB HBM3"), campaign.Gpu(1, "NVIDIA H100 80GB HBM3")]
    assert campaign.visible_gpus(gpus, {"CUDA_VISIBLE_DEVICES": "1"}) == [gpus[1]]
    assert campaign.visible_gpus(gpus, {"CUDA_VISIBLE_DEVICES": ""}) == []
    assert campaign.visible_gpus(gpus, {}) == gpus
    assert campaign.resolve_backend("auto", gpus) == "cuda"
    assert campaign.resolve_backend("auto", []) == "cpu"
    assert campaign.resolve_backend("cpu", gpus) == "cpu"


def test_bad_usage(tmp_path):
    r = run_campaign("--cases", "nope", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "campaign: error: --cases: no case 'nope'" in r.stderr
    r = run_campaign("--case-files", str(tmp_path / "missing.xml"), "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "missing.xml: no such file" in r.stderr
    r = run_campaign("summary", str(tmp_path / "nothing"))
    assert r.returncode == 2 and "no campaign manifest" in r.stderr


def test_sbatch_script_dry_run(tmp_path):
    out = tmp_path / "run"
    r = run_campaign(*[a if a != "cpu" else "cuda" for a in TINY], "--slurm", "--dry-run", "--partition", "gpu",
                     "--time-limit", "01:30:00", "--cpus-per-task", "4", "--jobs", "1",
                     "--sbatch-arg=--account=flume", "--out", str(out))
    assert r.returncode == 0, r.stdout + r.stderr
    script = (out / "slurm" / "campaign.sbatch").read_text()
    for line in ("#SBATCH --array=0,1%1", "#SBATCH --partition=gpu", "#SBATCH --time=01:30:00",
                 "#SBATCH --gres=gpu:1", "#SBATCH --cpus-per-task=4", "#SBATCH --account=flume",
                 f"#SBATCH --output={out}/logs/slurm-%A_%a.out"):
        assert line in script.splitlines(), (line, script)
    assert re.search(r"campaign\.py task \S+ \"\$SLURM_ARRAY_TASK_ID\"$", script, re.M), script
    assert subprocess.run(["bash", "-n", str(out / "slurm" / "campaign.sbatch")]).returncode == 0
    assert not (out / "slurm" / "jobid").exists()
    m = json.loads((out / "campaign.json").read_text())
    assert [c["name"] for c in m["cases"]] == ["still_water", "dam_break"] and m["backend"] == "cuda"
    assert all(c["weight"] and c["weight"] > 0 and math.isfinite(c["weight"]) for c in m["cases"])
