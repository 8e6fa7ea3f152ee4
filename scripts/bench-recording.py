#!/usr/bin/env python3
"""Recording speed of `conchrc run --video` against MuJoCo's own mujoco-record, side by side.

Not a test (no test measures time): the command behind docs/benchmarks.md's recording figures.

Each repetition runs, per size, mujoco-record (Debian's libmujoco-samples, in a private Xvfb) on
`conchrc model --export` with its offscreen buffer set to the size, and each conchrc binary given
(NAME=PATH) recording seed 1's run at the same size; the order of the two programs alternates
between repetitions. Frames per second are marginal: the difference of two runs of the same
simulated length, one at ~30 frames per second and one at 1, divided by the difference in frames,
so start-up and physics cancel. Per wall second and per CPU second (user + system of the process
and every child it waited for: llvmpipe's threads, the encoder thread, Xvfb). The ratio is the
twin's marginal rate over mujoco-record's of the same repetition; the table gives the median.

Fairness: mujoco-record renders MuJoCo's default free camera, so the twin records `--video-camera
free` (the same view) as well as `overview`; mujoco-record's frames come every 17 steps of 2 ms
(it waits until more than 1/30 s has passed), so the twin records at 1/0.034 frames per second and
both write the same number of frames; mujoco-record's own multisampling (the model's 4x) and font.

usage: scripts/bench-recording.py --out DIR [--reps 5] [--seconds 6] [--sizes 640x480,1280x720]
       [--variant NAME=PATH[:EXTRA ARGS]] ...   (default: after=build/app/conchrc)
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

STEP = 0.002  # the cell's timestep


def run(command, cwd=None):
    """Runs command; returns (wall s, CPU s of it and its children, exit code)."""
    start = time.monotonic()
    process = subprocess.Popen(command, cwd=cwd, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.monotonic() - start
    return wall, usage.ru_utime + usage.ru_stime, os.waitstatus_to_exitcode(status)


def record_frames(duration, fps):
    """mujoco-record's frame count: its loop, step by step (time accumulates as in MuJoCo)."""
    t, frametime, frames = 0.0, 0.0, 0
    while t < duration:
        if (t - frametime) > 1 / fps or frametime == 0:
            frames += 1
            frametime = t
        t += STEP
    return frames


def load():
    return float(open('/proc/loadavg').read().split()[0])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--out', required=True)
    parser.add_argument('--reps', type=int, default=5)
    parser.add_argument('--seconds', type=float, default=6.0)
    parser.add_argument('--sizes', default='640x480,1280x720')
    parser.add_argument('--variant', action='append', default=[],
                        help='NAME=PATH[:extra args]; camera "free" unless the extra args name one')
    args = parser.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    variants = args.variant or ['after=' + os.path.join(root, 'build/app/conchrc')]
    os.makedirs(args.out, exist_ok=True)
    log = open(os.path.join(args.out, 'log.jsonl'), 'a')

    duration = args.seconds
    n_fast, n_slow = record_frames(duration, 30), record_frames(duration, 1)
    interval = 17 * STEP  # mujoco-record's frame interval at 30 fps
    end = (n_fast - 1) * interval  # the twin's last frame: n_fast frames at 1/interval fps
    assert int(end) + 1 == n_slow, (end, n_slow)
    first = variants[0].split('=', 1)[1].split(':', 1)[0]

    rows = []
    for rep in range(args.reps):
        for size in args.sizes.split(','):
            width, height = map(int, size.split('x'))
            folder = os.path.join(args.out, size)
            cell = os.path.join(folder, 'cell', 'cell.xml')
            if not os.path.exists(cell):
                subprocess.run([first, 'model', '--export', os.path.dirname(cell)], check=True,
                               stdout=subprocess.DEVNULL)
                text = open(cell).read()
                text = re.sub(r'offwidth="\d+" offheight="\d+"',
                              'offwidth="%d" offheight="%d"' % (width, height), text)
                open(cell, 'w').write(text)

            def mujoco_record():
                for fps in (30, 1):
                    out = os.path.join(folder, 'rec.rgb')
                    wall, cpu, _ = run(['xvfb-run', '-a', 'mujoco-record', cell, str(duration),
                                        str(fps), out])
                    frames = os.path.getsize(out) // (3 * width * height)
                    os.remove(out)
                    yield 'mujoco-record', fps, frames, wall, cpu

            def twins():
                for variant in variants:
                    name, rest = variant.split('=', 1)
                    path, _, extra = rest.partition(':')
                    extra = extra.split()
                    camera = [] if '--video-camera' in extra else ['--video-camera', 'free']
                    for fps in (1 / interval, 1):
                        run_folder = os.path.join(folder, 'run-' + name)
                        subprocess.run(['rm', '-rf', run_folder])
                        video = os.path.join(folder, 'v-%s.mp4' % name)
                        wall, cpu, code = run(
                            [path, 'run', '--seed', '1', '--set', 'max_time=%g' % (duration + 1),
                             '--out', run_folder, '--video', video, '--video-size', size,
                             '--video-end', '%.6f' % end, '--video-fps', '%.9f' % fps] + camera +
                            extra)
                        manifest = json.load(open(os.path.join(run_folder, 'manifest.json')))
                        frames = manifest['videos'][0]['frames']
                        yield name, 30 if fps > 1 else 1, frames, wall, cpu

            programs = [mujoco_record, twins] if rep % 2 == 0 else [twins, mujoco_record]
            for program in programs:
                for name, fps, frames, wall, cpu in program():
                    row = {'rep': rep, 'size': size, 'name': name, 'fps': fps, 'frames': frames,
                           'wall': round(wall, 3), 'cpu': round(cpu, 3), 'load': load()}
                    rows.append(row)
                    log.write(json.dumps(row) + '\n')
                    log.flush()
                    print(json.dumps(row), flush=True)

    # marginal rates and ratios
    def marginal(rep, size, name, measure):
        fast = [r for r in rows if (r['rep'], r['size'], r['name'], r['fps']) ==
                (rep, size, name, 30)]
        slow = [r for r in rows if (r['rep'], r['size'], r['name'], r['fps']) == (rep, size, name, 1)]
        if not fast or not slow:
            return None
        return (fast[0]['frames'] - slow[0]['frames']) / (fast[0][measure] - slow[0][measure])

    names = [v.split('=', 1)[0] for v in variants]
    print('\nframes: mujoco-record %d and %d, the twin the same (%.4f fps, --video-end %.3f)' %
          (n_fast, n_slow, 1 / interval, end))
    print('loads: %.1f .. %.1f' % (min(r['load'] for r in rows), max(r['load'] for r in rows)))
    for size in args.sizes.split(','):
        for measure in ('cpu', 'wall'):
            reference = [marginal(rep, size, 'mujoco-record', measure) for rep in range(args.reps)]
            print('%s per %s second: mujoco-record %s fps' %
                  (size, measure, ' '.join('%.2f' % x for x in reference)))
            for name in names:
                own = [marginal(rep, size, name, measure) for rep in range(args.reps)]
                ratios = [a / b for a, b in zip(own, reference)]
                print('  %-10s %s fps, ratios %s, median %.3f' %
                      (name, ' '.join('%.2f' % x for x in own),
                       ' '.join('%.2f' % x for x in ratios), statistics.median(ratios)))


if __name__ == '__main__':
    sys.exit(main())
