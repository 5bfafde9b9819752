#!/usr/bin/env python3
"""Time in.settle with LIGGGHTS 3.8 (Debian package `liggghts`, /usr/bin/liggghts).

Usage: python3 run_bench.py [clean_runs_per_mode [max_tries_per_mode]]   (default 3, 10)

Before each run it waits (up to 10 min) until the whole machine has been >= 90 % idle
for 3 s, so that other work on this 2-core machine does not skew the timing. During
each run it compares the CPU time the whole machine used (from /proc/stat) with
the CPU time of this run (rusage); the excess ("other processes") is CPU that something
else took, and "steal" is time the hypervisor gave to other guests. The minimum
A run counts as clean when other processes took < 0.5 s of CPU and steal < 0.5 s;
runs are done as interleaved (1 core, 2 ranks) pairs until each mode has
clean_runs_per_mode clean ones (or max_tries pairs). The
minimum clean loop time per mode is the number to quote.
"""
import re, subprocess, sys, time, os, resource

N, STEPS = 28224, 4000
HERE = os.path.dirname(os.path.abspath(__file__))

def cpu():
    with open('/proc/stat') as f:
        v = [int(x) for x in f.readline().split()[1:]]
    v = v[:8]                             # user nice system idle iowait irq softirq steal
    idle = v[3] + v[4]
    return sum(v) - idle, sum(v), v[7]    # busy, total, steal jiffies

def own():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime

def wait_quiet(timeout=600):
    t0 = time.time()
    while time.time() - t0 < timeout:
        b0, a0, _ = cpu(); time.sleep(3); b1, a1, _ = cpu()
        if (b1 - b0) <= 0.10 * (a1 - a0):
            return True
    return False

def one(label, cmd, ranks):
    quiet = wait_quiet()
    hz = os.sysconf('SC_CLK_TCK')
    b0, _, s0 = cpu(); c0 = own(); t0 = time.time()
    out = subprocess.run(cmd + ['-in', 'in.settle', '-log', 'none'], cwd=HERE,
                         capture_output=True, text=True).stdout
    wall = time.time() - t0; b1, _, s1 = cpu(); mine = own() - c0
    m = re.search(r'Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms', out)
    if not m:
        print(label, 'FAILED'); print(out[-2000:]); return None, False
    t = float(m.group(1))
    other = (b1 - b0 - (s1 - s0)) / hz - mine   # CPU used by everything but this run
    steal = (s1 - s0) / hz
    print(f'{label}: {m.group(0)}  -> {N*STEPS/t/1e6:.3f} M particle-steps/s'
          f'  [wall {wall:.1f} s, own CPU {mine:.1f} s, other processes {max(other,0):.1f} s, steal {steal:.1f} s'
          f'{"" if quiet else ", machine was NOT idle before"}]',
          flush=True)
    return t, other < 0.5 and steal < 0.5

def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    tries = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    print(subprocess.run(['sh', '-c', "lscpu | grep 'Model name'"], capture_output=True, text=True).stdout.strip())
    print(time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime()), flush=True)
    modes = [('1 core', ['taskset', '-c', '1', 'liggghts'], 1),
             ('2 ranks', ['mpirun', '--allow-run-as-root', '-np', '2', 'liggghts'], 2)]
    # interleaved (1 core, 2 ranks) pairs, so that both see similar host conditions
    res = {m[0]: [] for m in modes}
    pairs = []
    for i in range(tries):
        got = {}
        for mode, cmd, ranks in modes:
            t, ok = one(f'{mode} run {i+1}', cmd, ranks)
            if t and ok:
                res[mode].append(t); got[mode] = t
        if len(got) == 2:
            pairs.append(got['1 core'] / got['2 ranks'])
        if min(len(v) for v in res.values()) >= runs:
            break
    for mode, ts in res.items():
        if ts:
            t = min(ts)
            print(f'best clean {mode}: {t:.3f} s  {N*STEPS/t/1e6:.3f} M particle-steps/s'
                  f'  ({len(ts)} clean runs: {", ".join(f"{x:.2f}" for x in ts)} s)')
        else:
            print(f'{mode}: no clean run')
    if pairs:
        print('2-rank speed-up in clean interleaved pairs: ' + ', '.join(f'{x:.2f}' for x in pairs))

main()
