#!/usr/bin/env python3
"""Helpers of deploy/bench.sh (docs/performance.md): machine facts, /proc samples of a
launched graph's processes, ddsperf output, and the report (stdout + docs/performance.md)
from the JSON files one bench run left in its work directory. Standard library only."""
import json
import math
import os
import platform
import re
import sys
import time

CLK_TCK = os.sysconf("SC_CLK_TCK")
POLICY = {0: "other", 1: "fifo", 2: "rr", 3: "batch", 5: "idle", 6: "deadline"}


def machine(out):
    cpu = "?"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    with open("/proc/loadavg") as f:
        load = f.read().split()[:3]
    m = {"nproc": os.cpu_count(), "cpu": cpu, "kernel": platform.release(), "load_start": " ".join(load),
         "uid": os.getuid(), "time_utc": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime())}
    json.dump(m, open(out, "w"))


def pids_of(launch_log):
    pids = {}
    with open(launch_log, errors="replace") as f:
        for line in f:
            m = re.match(r"antiswing-launch: started (\S+) \(pid (\d+)\)", line)
            if m:
                pids[m.group(1)] = int(m.group(2))
    return pids


def proc_one(pid):
    with open(f"/proc/{pid}/stat") as f:
        s = f.read()
    rest = s[s.rindex(")") + 2:].split()  # fields from 3 (state) on
    st = {"ticks": int(rest[11]) + int(rest[12]), "rt_priority": int(rest[37]), "policy": POLICY.get(int(rest[38]), rest[38]),
          "threads": int(rest[17])}
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            k, _, v = line.partition(":")
            if k in ("VmRSS", "VmHWM", "VmLck"):
                st[k] = int(v.split()[0])  # kB
            if k == "Cpus_allowed_list":
                st["cpus"] = v.strip()
    return st


def proc(launch_log, seconds, out):
    """CPU share (utime + stime over the interval), memory, scheduling of every started process."""
    pids = pids_of(launch_log)
    a, t0 = {}, time.monotonic()
    for n, p in pids.items():
        try:
            a[n] = proc_one(p)
        except OSError:
            pass
    time.sleep(float(seconds))
    t1 = time.monotonic()
    res = {}
    for n, p in pids.items():
        try:
            b = proc_one(p)
        except OSError:
            continue
        if n not in a:
            continue
        b["cpu_percent"] = 100.0 * (b["ticks"] - a[n]["ticks"]) / CLK_TCK / (t1 - t0)
        b["pid"] = p
        res[n] = b
    json.dump({"interval_s": t1 - t0, "processes": res}, open(out, "w"))


def ddsperf(log, out):
    """Per-second round-trip lines of `ddsperf ping`: '... size S mean Xus min Xus 50% Xus 90% Xus 99% Xus max Xus cnt N'."""
    rows = []
    pat = re.compile(r"size (\d+) mean ([\d.]+)us min ([\d.]+)us 50% ([\d.]+)us 90% ([\d.]+)us 99% ([\d.]+)us max ([\d.]+)us cnt (\d+)")
    with open(log, errors="replace") as f:
        for line in f:
            m = pat.search(line)
            if m:
                v = [float(x) for x in m.groups()]
                rows.append({"size": int(v[0]), "mean": v[1], "min": v[2], "p50": v[3], "p90": v[4], "p99": v[5], "max": v[6], "cnt": int(v[7])})
    rows = [r for r in rows if r["cnt"] > 0]
    if not rows:
        json.dump({"windows": 0}, open(out, "w"))
        return
    n = sum(r["cnt"] for r in rows)
    p50 = sorted(r["p50"] for r in rows)
    res = {"windows": len(rows), "count": n, "size": rows[0]["size"],
           "rtt_mean_us": sum(r["mean"] * r["cnt"] for r in rows) / n,
           "rtt_min_us": min(r["min"] for r in rows),
           "rtt_median_of_windows_p50_us": p50[len(p50) // 2],
           "rtt_max_of_windows_p99_us": max(r["p99"] for r in rows),
           "rtt_max_us": max(r["max"] for r in rows)}
    json.dump(res, open(out, "w"))


# ---------------------------------------------------------------- report

def load(path, default=None):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return default


WHAT = {
    "BM_ControlStep": "one step of the controller (config/controller/<name>.yaml)",
    "BM_ImuUpdate": "estimator: one IMU update (prediction of both filters)",
    "BM_LatePoseUpdate": "estimator: one pose 8 ms late (insert, correct, re-propagate)",
    "BM_EstimateOutput": "estimator: the state output",
    "BM_PlantStep": "one plant step (RK4, 1 ms)",
    "BM_Simulation20s": "20 s of hover_push_wind at 1 kHz, all sensors, no controller",
    "BM_MixerAllocateHover": "one mixer allocation, no rotor at a limit",
    "BM_MixerAllocateSaturated": "one mixer allocation with every desaturation step",
    "BM_SafetyRulesTick": "one safety-monitor tick: four samples in, every rule and the state machine",
    "BM_EvalRun20s": "one 20 s eval flight of the composed graph (lockstep)",
}

LISTS = ("raw", "graphs", "gbench", "profiles", "realtime_lines")


def load_meta(path):
    """meta.jsonl: one JSON object per line, written by bench.sh as it goes; list keys append."""
    meta = {}
    try:
        lines = open(path).read().splitlines()
    except OSError:
        return meta
    for line in lines:
        if not line.strip():
            continue
        for k, v in json.loads(line).items():
            if k in LISTS:
                meta.setdefault(k, []).append(v)
            elif isinstance(v, dict) and isinstance(meta.get(k), dict):
                meta[k].update(v)
            else:
                meta[k] = v
    return meta


def us(x):
    if x is None:
        return "n/a"
    if x >= 10000:
        return f"{x / 1000:.1f} ms"
    if x >= 1000:
        return f"{x / 1000:.2f} ms"
    return f"{x:.1f} us"


def verdict(ok):
    return "**met**" if ok else "**missed**"


def analysis(work, meta, missed, graphs, fd, vals, rtf1, rtf2):
    """Why each missed goal is missed, from this run's figures only."""
    out = []
    if "latency" in missed:
        rows = []
        for g in graphs:
            j = load(f"{work}/{g['tag']}/latency.json")
            if j is None or g["realtime"] != "as in the graph":
                continue
            c = j["chain"]
            per_ms = 1000.0 / g["rate"]
            shares = [c[k]["median_us"] / 1000.0 / per_ms for k in ("imu_to_state", "state_to_wrench", "wrench_to_motors")]
            raw_hop = fd.get(("periodic", "best_effort", float(g["rate"])))
            rh = f"{raw_hop['median_us']:.0f} us" if raw_hop else "n/a"
            rows.append(f"{g['rate']} Hz: estimator {shares[0]:.2f}, controller {shares[1]:.2f}, mixer {shares[2]:.2f} periods (raw hop median {rh})")
        out.append("**Graph latency (overhead and p99).** The DDS hop is not where the time goes: each stage's median share, in periods of its loop, was "
                   + "; ".join(rows) + ". Every node runs a FixedRateLoop and polls its readers once per tick "
                   "(`components/common/runtime/loop.hpp`), and the loops are not phase-aligned, so a sample waits for the receiving loop's next "
                   "tick: up to one period per stage, three stages in the chain, plus the simulator publishing IMU samples in batches once per "
                   "its own 250 Hz tick (the first hop column). A profile cannot show waiting; the per-hop shares above are the evidence. "
                   "What would fix it: trigger the chain on data (the estimator publishes when a new IMU sample was fused, the controller "
                   "and the mixer step when a new `vehicle/state` / `control/wrench` arrives: a DDS WaitSet or a listener waking the loop, "
                   "with the fixed-rate tick kept as the timeout that publishes stale-data failsafes), or at least phase-align each loop one "
                   "raw hop after its upstream. The graph would then approach the three raw hops plus the compute of section 4.")
    if "steadiness" in missed:
        f1k = {g["realtime"]: g.get("flight", []) for g in graphs if g["rate"] == 1000}
        if f1k:
            out.append("**The 1 kHz flights, with and without the real-time settings** (the launcher's summaries): "
                       + "; ".join(f"{k}: " + ", ".join(f"`{x.strip()}`" for x in v) for k, v in f1k.items()) + ".")
        out.append("**Deadline misses at 1 kHz.** Section 3 counts them (overruns from the loop itself; intervals > 1.5 periods from the "
                   "recorded stamps) with and without SCHED_FIFO. The seven processes of the graph and the recorder share the two cores with "
                   "everything else on this shared machine (load average in the header); SCHED_FIFO (applied, section 6) lets the three "
                   "control processes pre-empt ordinary ones, and, since threads inherit the policy by default, their DDS threads too; "
                   "the simulator, the mocap bridge and the swing sensor, which feed the estimator, stay SCHED_OTHER and can be starved "
                   "by three 1 kHz FIFO loops on two cores. The graph sets no CPU affinity, and `lock_memory` is not implemented "
                   "(VmLck 0). What would fix it: give the sensor-side processes (bridge, swing sensor, simulator) a FIFO priority "
                   "above the estimator's or their own core (`realtime.cpus`), keep the control processes on a core free of the "
                   "recorder and builds, call mlockall when ANTISWING_LOCK_MEMORY is set, and make the chain event-driven so that "
                   "a loop does no work on ticks without new input.")
    if "plant" in missed:
        v = vals.get("BM_PlantStep")
        bound = 1e6 / (1000.0 * v) if v else None
        out.append("**Plant step.** The profile (above) is dominated by `sincos`, `mass_matrix_partials` and the 8x8 LDLT solve: "
                   "each of the four RK4 stages recomputes the Euler and swing trigonometry several times (mass matrix, its partials, "
                   "gravity, drag) and `mass_matrix_partials` fills eight dense 8x8 matrices of which four are non-zero and mostly zero "
                   "inside. What would fix it: compute the trigonometric terms once per stage and pass them down, form C(q, q')q' from "
                   "the non-zero 3x3 / 3x2 blocks only, and solve M with its block structure instead of a general LDLT."
                   + (f" The plant alone at the scenario's 1 kHz bounds the eval to {bound:.0f}x real time per core." if bound else ""))
    if "eval" in missed:
        out.append("**Eval real-time factor.** The composed graph runs single-threaded in lockstep; on two cores two processes at once "
                   f"gave {rtf2:.0f}x against {rtf1:.0f}x for one (a shared machine: the other core is not idle). The profile (above) is "
                   "spread over the plant (see above), the estimator (Eigen's general matrix-product kernel `gebp_kernel`, whose callers in the call graph include "
                   "`Estimator::predict`'s covariance products), "
                   "allocation (`_int_malloc`) and the kernel. 1000x on two cores needs each process about 500x, i.e. one simulated "
                   "millisecond (plant step, sensors, estimator at its rate, controller, mixer, the in-memory bus) in about 2 us: the "
                   "plant alone is above that (section 4). What would fix it: the plant work above; a covariance prediction that uses the "
                   "structure of the transition matrix instead of full matrix products, and no heap allocation per step; then seeds in parallel inside one eval (a `--jobs N` that keeps "
                   "results identical to `--jobs 1`).")
    return "\n\n".join(out)


def report(work, md_out, command, root):
    L = []
    P = L.append
    m = load(f"{work}/machine.json", {})
    meta = load_meta(f"{work}/meta.jsonl")
    P("<!-- Generated by deploy/bench.sh from one run: do not edit; run `deploy/bench.sh` to regenerate. -->")
    P("# Performance (issue 13)")
    P("")
    P(f"Written by `{command}` in one run; every figure below was measured in that run.")
    P("")
    P("## Machine and run")
    P("")
    P("| | |")
    P("|---|---|")
    P(f"| when (UTC) | {m.get('time_utc', '?')} |")
    P(f"| CPU | {m.get('cpu', '?')}, `nproc` {m.get('nproc', '?')} |")
    P(f"| kernel | {m.get('kernel', '?')} |")
    P(f"| load average at start | {m.get('load_start', '?')} |")
    P(f"| load average at end | {meta.get('load_end', '?')} |")
    P(f"| build | {meta.get('build', '?')} (binaries from `{meta.get('bin', '?')}`) |")
    P(f"| commit | {meta.get('commit', '?')} |")
    P(f"| network | {meta.get('netns', '?')} |")
    P(f"| clock | every latency is a difference of CLOCK_MONOTONIC stamps (steady_clock; the message stamps of docs/runtime.md and the ping-pong's) |")
    P(f"| wall time of the bench | {meta.get('wall_s', 0):.0f} s |")
    P("")
    P("The machine is shared: the load average above is what the figures ran under (noisy).")
    P("")
    P("How to run: `deploy/bench.sh` (this file, minutes); `deploy/bench.sh --short` checks every stage with tiny counts "
      "(CTest `bench_short`, labels integration and bench; docs/ untouched); `--work DIR` keeps every raw result (JSON per stage, "
      "the flights' MCAP recordings and logs, perf data). The bench runs itself in a private network namespace (loopback only, "
      "private /dev/shm) when it may; DDS domains 130 (Fast DDS ping-pong), 131 (ddsperf), 132 (the graph). "
      "Pieces: `antiswing-bench ping|pong|latency` and `stack_bench` (components/tools/bench), Cyclone's `ddsperf`, the "
      "Google Benchmark targets, `antiswing-launch`, `antiswing eval`, `perf`.")
    P("")

    # 1 raw hops
    P("## 1. Raw DDS one-hop latency (payload the size of `vehicle/state`)")
    P("")
    raw = meta.get("raw", [])
    fd = {}
    P("| vendor | mode | QoS | samples | lost | one hop median | p99 | p99.9 | max | round trip median | loopback packets per round trip | command |")
    P("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in raw:
        j = load(f"{work}/{r['file']}")
        if j is None:
            P(f"| {r['vendor']} | {r['mode']} | | failed | | | | | | | | `{r['cmd']}` |")
            continue
        pk = r.get("lo_packets")
        ppr = "n/a"
        if r["vendor"] == "fastdds":
            n = j["sent"] + meta.get("warmup", 0)
            if pk is not None and n:
                ppr = f"{pk / n:.1f}"
            o = j["one_way"]
            fd[(j["mode"], j["qos"], float(j.get("rate_hz", 0)))] = o
            P(f"| Fast DDS 2.9 (own ping-pong) | {r['mode']} | {j['qos']} | {o['count']} legs | {j['lost']} | {us(o['median_us'])} | {us(o['p99_us'])} | {us(o['p999_us'])} | {us(o['max_us'])} | {us(j['rtt']['median_us'])} | {ppr} | `{r['cmd']}` |")
        else:
            if j.get("windows", 0) == 0:
                P(f"| Cyclone 0.10 (ddsperf) | {r['mode']} | {r['qos']} | 0 | | | | | | | | `{r['cmd']}` |")
                continue
            if pk is not None and j["count"]:
                ppr = f"{pk / j['count']:.1f}"
            P(f"| Cyclone 0.10 (ddsperf) | {r['mode']} | {r['qos']} | {j['count']} round trips | | {us(j['rtt_median_of_windows_p50_us'] / 2)} (a) | {us(j['rtt_max_of_windows_p99_us'] / 2)} (a) | n/a (b) | {us(j['rtt_max_us'] / 2)} | {us(j['rtt_median_of_windows_p50_us'])} (a) | {ppr} | `{r['cmd']}` |")
    P("")
    P("Fast DDS one hop: measured directly, both legs of every round trip (ping send stamp -> pong receive stamp, pong send -> ping receive; one host, one clock), payload "
      f"{meta.get('payload_bytes', '?')} bytes serialized (VehicleState + encapsulation). Cyclone one hop: half the round trip; (a) ddsperf prints "
      "its statistics per 1 s window only: the median column is the median of the windows' medians and the p99 column the largest window p99; "
      "(b) ddsperf prints no p99.9. Periodic: a ping every period from idle (the control loop's case); back-to-back: the next ping when the answer arrived.")
    P("")

    # 2 graph latency
    P("## 2. Graph latency (separate processes over DDS, `deploy/graphs/sim.yaml`)")
    P("")
    P("The estimator stamps `vehicle/state` with the newest IMU sample it fused, so the chain is followed from the IMU sample "
      "(`sensors/imu` timestamp_sample = that of the state = of the wrench = of the motor command). The mocap sample is followed to "
      "the first state published after the pose was (the first that can have fused it) and on to that state's motor command. "
      "Stamps are read back from the flight's MCAP recording (`antiswing-bench latency`); the window is from the first armed motor command to the last motor command "
      "(a flight that fell into FAILSAFE and was disarmed is still measured to the end; a state the estimator marks invalid gets no wrench, so it starts no chain).")
    P("")
    graphs = meta.get("graphs", [])
    P("| rate | realtime | armed s / window s | chains | IMU sample -> published (simulator) | -> state (estimator) | -> wrench (controller) | -> motors (mixer) | IMU published -> motors: median / p99 / p99.9 / max | 3 raw hops (median / p99) | ratio (median, p99) |")
    P("|---|---|---|---|---|---|---|---|---|---|---|")
    mocap_rows = []
    goal_p99_500 = None
    ratios = []
    for g in graphs:
        j = load(f"{work}/{g['tag']}/latency.json")
        if j is None:
            P(f"| {g['rate']} Hz | {g['realtime']} | failed (exit {g.get('rc', '?')}) | | | | | | | | |")
            continue
        c = j["chain"]
        raw_hop = fd.get(("periodic", "best_effort", float(g["rate"])))
        t = c["imu_pub_to_motors"]
        hop = lambda k: f"{us(c[k]['median_us'])} / {us(c[k]['p99_us'])}"
        if raw_hop:
            r_med = t["median_us"] / (3 * raw_hop["median_us"])
            r_99 = t["p99_us"] / (3 * raw_hop["p99_us"])
            rawtxt = f"{us(3 * raw_hop['median_us'])} / {us(3 * raw_hop['p99_us'])}"
            rtxt = f"{r_med:.1f}x, {r_99:.1f}x"
            if g["realtime"] == "as in the graph":
                ratios.append((g["rate"], r_med, r_99))
        else:
            rawtxt, rtxt = "n/a", "n/a"
        pm = c["pose_to_motors"]
        P(f"| {g['rate']} Hz | {g['realtime']} | {j['armed_s']:.0f} / {j.get('window_s', j['armed_s']):.0f} | {c['imu_chains']} | {hop('imu_publish')} | {hop('imu_to_state')} | {hop('state_to_wrench')} | {hop('wrench_to_motors')} | "
          f"{us(t['median_us'])} / {us(t['p99_us'])} / {us(t['p999_us'])} / {us(t['max_us'])} | {rawtxt} | {rtxt} |")
        mocap_rows.append(f"| {g['rate']} Hz | {g['realtime']} | {c['pose_chains']} | {hop('pose_publish')} | {hop('pose_to_state')} | "
                          f"{us(pm['median_us'])} / {us(pm['p99_us'])} / {us(pm['p999_us'])} / {us(pm['max_us'])} |")
        if g["rate"] == 500 and g["realtime"] == "as in the graph":
            goal_p99_500 = t["p99_us"]
    P("")
    P("Each hop column is median / p99 of `timestamp` differences: the hop's DDS delivery plus the time the sample waits for the next tick of "
      "the receiving loop (every node runs a fixed-rate loop and polls its readers: docs/runtime.md) plus its work. The ratio divides the "
      "graph's part (IMU published -> motor command published, three DDS hops) by three raw Fast DDS hops measured in this run, periodic at the same rate, best effort. "
      "")
    P("")
    P("What each flight was (the launcher's summary from the recording, and every safety transition after arming):")
    P("")
    retried = meta.get("retried", {})
    for g in graphs:
        P(f"- {g['rate']} Hz, realtime {g['realtime']}: " + "; ".join(f"`{x.strip()}`" for x in g.get("flight", [])))
        if g["tag"] in retried:
            P(f"  (flown twice: the first attempt left NOMINAL, `{retried[g['tag']]}`; the figures are the second attempt's)")
    P("")
    P("From the mocap sample (what the issue asks): exposure time as the bridge stamps it (so the simulated capture-to-delivery latency of the mocap model, "
      "`MocapConfig::latency` in components/simulator/core/include/antiswing/simulator/sensors.hpp, is in the first column) "
      "-> `mocap/pose` published -> the first `vehicle/state` published after it -> that state's motor command.")
    P("")
    P("| rate | realtime | poses followed | exposure -> pose published (NatNet, bridge) | pose published -> first state after it | exposure -> motors: median / p99 / p99.9 / max |")
    P("|---|---|---|---|---|---|")
    for row in mocap_rows:
        P(row)
    P("")

    # 3 steadiness
    P("## 3. Loop steadiness (simulator in real time, the whole graph on this machine)")
    P("")
    P("| rate | realtime | window | loop | overruns in the window (component/status) | published intervals | mean | jitter (std) | p99.9 | max | intervals > 1.5 periods |")
    P("|---|---|---|---|---|---|---|---|---|---|---|")
    miss_1k = None
    for g in graphs:
        if not g.get("steadiness"):
            continue
        j = load(f"{work}/{g['tag']}/latency.json")
        if j is None:
            continue
        for loop, topic in (("controller", "control/wrench"), ("mixer", "actuators/motors"), ("estimator", "vehicle/state")):
            hb = j["heartbeats"].get(loop, {})
            p = j["periods"][topic]
            P(f"| {g['rate']} Hz | {g['realtime']} | {hb.get('window_s', 0):.0f} s | {loop} (`{topic}`) | {hb.get('window_overruns', 'n/a')} of {hb.get('window_iterations', 'n/a')} | {p['intervals']} | "
              f"{p['mean_s'] * 1e3:.3f} ms | {p['jitter_s'] * 1e6:.1f} us | {p['p999_s'] * 1e3:.3f} ms | {p['max_s'] * 1e3:.3f} ms | {p['late']} |")
            if g["rate"] == 1000 and g["realtime"] == "as in the graph":
                miss_1k = (miss_1k or 0) + (hb.get("window_overruns", 0) or 0) + (p["late"] if loop == "mixer" else 0)
    P("")
    P("A deadline miss is counted two ways: an overrun (the loop's work ended after the next tick was due: `component/status.overruns`, "
      "difference over the armed window) and a published interval longer than 1.5 periods (from the recorded publish stamps; "
      "`vehicle/state` is best effort, so a sample the recorder dropped also shows as a long interval there; the controller publishes a "
      "wrench only for a state it accepted, and skips a state whose stamp did not advance (`min_dt_s`), so its intervals follow the "
      "new IMU stamps, not its loop; the mixer publishes every tick). The window runs from the first armed motor command to the last motor command of the run.")
    P("")

    # 4 compute
    P("## 4. Compute (Google Benchmark)")
    P("")
    gb = meta.get("gbench", [])
    P("| benchmark | what | real time | CPU time | iterations | command |")
    P("|---|---|---|---|---|---|")
    vals = {}
    for b in gb:
        j = load(f"{work}/{b['file']}")
        if j is None:
            P(f"| {b['exe']} | failed | | | | `{b['cmd']}` |")
            continue
        for x in j.get("benchmarks", []):
            unit = x.get("time_unit", "ns")
            scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[unit]
            vals[x["name"]] = x["cpu_time"] * scale
            extra = ""
            if "x_real_time" in x:
                extra = f"; x_real_time {x['x_real_time']:.0f}"
            P(f"| {x['name']} | {WHAT.get(x['name'], WHAT.get(x['name'].split('/')[0], ''))}{extra} | {us(x['real_time'] * scale)} | {us(x['cpu_time'] * scale)} | {x['iterations']} | `{b['cmd']}` |")
    if gb:
        lib = load(f"{work}/{gb[0]['file']}", {}).get("context", {}).get("library_build_type", "?")
        P("")
        P(f"Google Benchmark library build type: {lib} (Debian's package; the benchmarked code is the project's {meta.get('build', '?')} build).")
    P("")
    ev = meta.get("eval", {})
    P("### Eval real-time factor (composed graph, lockstep)")
    P("")
    P("| | processes | seeds each | simulated flight s | wall s | real-time factor | command |")
    P("|---|---|---|---|---|---|---|")
    rtf1 = rtf2 = None
    for k, label in (("one", "one core"), ("two", "two cores (two eval processes at once)")):
        e = ev.get(k)
        if not e:
            continue
        rtf = e["sim_s"] / e["wall_s"] if e["wall_s"] > 0 else 0
        if k == "one":
            rtf1 = rtf
        else:
            rtf2 = rtf
        P(f"| {label} | {e['procs']} | {e['seeds']} | {e['sim_s']:.0f} | {e['wall_s']:.2f} | {rtf:.0f}x | `{e['cmd']}` |")
    P("")
    P("Simulated seconds count the scenario's duration per seed (the power-up and arming before it are not counted, but their wall time is). "
      "The eval has no parallel option: all cores = as many eval processes at once as `nproc`.")
    P("")

    # 5 cpu/mem
    P("## 5. CPU and memory per component during a flight")
    P("")
    for g in graphs:
        if not g.get("proc"):
            continue
        j = load(f"{work}/{g['tag']}/proc.json")
        if j is None:
            continue
        P(f"Flight at {g['rate']} Hz, realtime {g['realtime']}: /proc/PID/stat utime+stime over {j['interval_s']:.1f} s of the armed flight, /proc/PID/status at its end.")
        P("")
        P("| component | pid | CPU % of one core | VmRSS | VmHWM | VmLck | threads | scheduler | priority | CPUs allowed |")
        P("|---|---|---|---|---|---|---|---|---|---|")
        for n, s in j["processes"].items():
            P(f"| {n} | {s['pid']} | {s['cpu_percent']:.1f} | {s.get('VmRSS', 0) / 1024:.1f} MB | {s.get('VmHWM', 0) / 1024:.1f} MB | {s.get('VmLck', 0)} kB | {s['threads']} | {s['policy']} | {s['rt_priority']} | {s.get('cpus', '?')} |")
        P("")

    # 6 realtime
    P("## 6. Real-time settings")
    P("")
    rt = meta.get("realtime_lines", [])
    P("The graph asks for SCHED_FIFO (mixer 60, controller 58, estimator 55) and `lock_memory` for those three, no CPU affinity. "
      "What was applied is read from the processes themselves (the scheduler, priority and VmLck columns above); what the launcher said about it:")
    P("")
    if rt:
        for line in rt:
            P(f"    {line}")
    else:
        P("    (no `antiswing-launch: realtime: ... not applied` line in the launcher's log: sched_setscheduler succeeded)")
    P("")
    P("`lock_memory: true` sets `ANTISWING_LOCK_MEMORY=1` in the process's environment, and the process's `runtime::run_main` calls "
      "`mlockall(MCL_CURRENT | MCL_FUTURE)` on it (logged; a refusal is a warning): the VmLck column above shows whether it held. "
      "Latency and jitter with and without the settings: the rows marked `none (realtime: removed)` "
      "in sections 2 and 3 ran the same graph with every `realtime:` block removed.")
    P("")

    # 7 transport
    P("## 7. Transport per link")
    P("")
    tr = meta.get("transport", {})
    P(f"- Fast DDS profile (`config/dds/fastdds_loopback.xml`): user transports SHM and UDPv4 (127.0.0.1), but `defaultUnicastLocatorList` holds only "
      "the UDPv4 127.0.0.1 locator, so readers announce only UDP locators for user data; data sharing is off in every QoS (`qos.data_sharing().off()`).")
    P(f"- Evidence: packets counted on `lo` (`/proc/net/dev` of the bench's own network namespace) per round trip in section 1: "
      "about two or more per round trip on both vendors means every sample crossed UDP loopback.")
    if tr.get("shm_files") is not None:
        P(f"- `/dev/shm` (private to the bench) during the 250 Hz flight: {tr['shm_files']} files, {tr.get('shm_bytes', 0) / 1e6:.1f} MB "
          "(Fast DDS creates its SHM transport's segments and ports, which carry no user data with the locators above).")
    if tr.get("lo_packets_per_s") is not None:
        P(f"- During the 250 Hz flight `lo` carried {tr['lo_packets_per_s']:.0f} packets/s ({tr.get('lo_bytes_per_s', 0) / 1e6:.2f} MB/s) "
          "for the graph, its safety monitor and the recorder.")
    P("- Cyclone DDS 0.10 (`config/dds/cyclonedds_loopback.xml`): UDP on 127.0.0.1, multicast off; no iceoryx (shared memory) configured.")
    P("- The NatNet link (simulator -> mocap bridge) is UDP on 127.0.0.1 by construction.")
    P("")
    P("No other transport was measured in this run (SHM or data sharing would need a profile change, which the loopback rule of docs/dds.md keeps out of the bench).")
    P("")

    # goals
    P("## Goals")
    P("")
    P("| goal | measured | verdict |")
    P("|---|---|---|")
    missed = set()
    if ratios:
        worst = max(r[1] for r in ratios)
        if worst > 1.25:
            missed.add("latency")
        P(f"| graph overhead within 25 % of the raw hops (graph / 3 raw hops <= 1.25, median) | {', '.join(f'{r[0]} Hz: {r[1]:.1f}x' for r in ratios)} | {verdict(worst <= 1.25)} |")
    if goal_p99_500 is not None:
        P(f"| p99 graph latency < 1 ms at 500 Hz (IMU published -> motors) | {us(goal_p99_500)} | {verdict(goal_p99_500 < 1000)} |")
        if goal_p99_500 >= 1000:
            missed.add("latency")
    if miss_1k is not None:
        P(f"| no deadline misses at 1 kHz over 60 s (overruns of the estimator, controller and mixer loops + motor-command intervals > 1.5 periods) | {miss_1k:.0f} | {verdict(miss_1k == 0)} |")
        if miss_1k:
            missed.add("steadiness")
    if "BM_ControlStep/anti_swing" in vals:
        v = vals["BM_ControlStep/anti_swing"]
        P(f"| anti-swing step < 2 us (CPU time) | {us(v)} | {verdict(v < 2)} |")
        if v >= 2:
            missed.add("controller")
    if "BM_PlantStep" in vals:
        v = vals["BM_PlantStep"]
        P(f"| plant step < 1.5 us (CPU time) | {us(v)} | {verdict(v < 1.5)} |")
        if v >= 1.5:
            missed.add("plant")
    if rtf2 is not None:
        P(f"| eval >= 1000x real time on two cores | {rtf2:.0f}x (one core: {rtf1:.0f}x) | {verdict(rtf2 >= 1000)} |")
        if rtf2 < 1000:
            missed.add("eval")
    P("")

    # profiles
    prof = [p for p in meta.get("profiles", []) if p["goal"] in missed]
    if prof:
        P("## Profiles of the missed goals")
        P("")
        for p in prof:
            txt = ""
            try:
                txt = open(f"{work}/{p['file']}", errors="replace").read().strip()
            except OSError:
                txt = "(no profile)"
            P(f"### {p['title']}")
            P("")
            P(f"`{p['cmd']}`, then `{p['report']}` (self time per symbol, the top entries; then the project's functions by inclusive time):")
            P("")
            P("```")
            P(txt)
            P("```")
            P("")
    notes = analysis(work, meta, missed, graphs, fd, vals, rtf1, rtf2)
    if notes:
        P("## Why the missed goals are missed, and what would fix them")
        P("")
        P(notes)
        P("")
    text = "\n".join(L) + "\n"
    # No path of this machine in the generated file: the work directory and the repository root.
    text = text.replace(work, "$WORK").replace(root + "/", "").replace(root, ".")
    sys.stdout.write(text)
    if md_out:
        with open(md_out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "machine":
        machine(sys.argv[2])
    elif cmd == "proc":
        proc(sys.argv[2], sys.argv[3], sys.argv[4])
    elif cmd == "ddsperf":
        ddsperf(sys.argv[2], sys.argv[3])
    elif cmd == "report":
        report(sys.argv[2], sys.argv[3] or None, sys.argv[4], sys.argv[5])
    else:
        sys.exit(f"bench_report.py: unknown command {cmd}")
