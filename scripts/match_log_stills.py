#!/usr/bin/env python3
"""Why a team's field robots stand still (docs/vss.md): reads `robosoccer play --record`
logs and counts, over the frames of play (after GAME_ON, until the referee's next
command), the field robots (not the goalkeeper) that moved under 50 mm/s over the last
0.1 s: by position and mode, by the command sent (zero, tiny, turning on the spot,
driving but not moving, and what is near those), how far from their own target, and how
far the tracker's picture of our robots is from what the simulator reported.

usage: scripts/match_log_stills.py LOG [LOG...]"""
import json, math, sys, collections

def load(path):
    scene, frames = None, []
    with open(path) as f:
        for line in f:
            if not line.endswith("\n"):
                break
            m = json.loads(line)
            if m["type"] == "scene":
                scene = m
            else:
                frames.append(m)
    return scene, frames

def main(paths):
    C = collections.Counter()
    modes_still = collections.Counter(); modes_all = collections.Counter()
    cmd_class = collections.Counter()
    target_dist_still = []
    track_err = []
    ref_counter = collections.Counter()
    stuck_near = collections.Counter()
    spans = []
    for path in paths:
        scene, frames = load(path)
        state = "GAME_ON"  # until told
        hist = {}
        still_since = {}
        L, W = scene["field"]["length"] / 2, scene["field"]["width"] / 2
        # Our team: the one whose robots say what they think.
        team = next((r["team"] for f in frames for r in f["robots"] if r.get("thought")), "blue")
        for i, f in enumerate(frames):
            for e in f.get("events", []):
                if e["kind"] == "referee":
                    state = e["text"].split()[0]
                    ref_counter[state] += 1
            ours = [r for r in f["robots"] if r["team"] == team]
            det = f.get("detections") or {"robots": [], "balls": []}
            for r in ours:
                d = min([math.hypot(p[0] - r["x"], p[1] - r["y"]) for t, p in det["robots"] if t == team] or [float("nan")])
                if i % 6 == 0:
                    track_err.append(d)
            if state != "GAME_ON":
                C["frames_not_game_on"] += 1
                continue
            C["frames_game_on"] += 1
            ball = f.get("ball")
            for r in ours:
                th = r.get("thought") or {}
                pos, mode = th.get("position", "?"), th.get("mode", "?")
                h = hist.setdefault(r["id"], collections.deque(maxlen=7))
                h.append((f["t"], r["x"], r["y"]))
                if pos == "goalkeeper" or len(h) < 7:
                    continue
                dt = h[-1][0] - h[0][0]
                if dt <= 0:
                    continue
                v = math.hypot(h[-1][1] - h[0][1], h[-1][2] - h[0][2]) / dt  # mm/s
                key = (pos, mode + (" unsticking" if th.get("unsticking") else ""))
                modes_all[key] += 1
                C["field_frames"] += 1
                still = v < 50
                if still:
                    C["field_still"] += 1
                    modes_still[key] += 1
                    l, rr = r.get("wheels") or (0, 0)
                    m = max(abs(l), abs(rr))
                    if m < 10: cls = "zero (<10 mm/s)"
                    elif m < 100: cls = "tiny (<100)"
                    elif l * rr < 0 and abs(l + rr) < 0.3 * m: cls = "turning on the spot"
                    elif m < 300: cls = "small (100-300)"
                    else: cls = "driving >=300 but not moving"
                    cmd_class[cls] += 1
                    if cls.startswith("driving"):
                        # what is it against?
                        near_robot = min([math.hypot(o["x"] - r["x"], o["y"] - r["y"]) for o in f["robots"] if o is not r] or [1e9])
                        wall = min(L - abs(r["x"]), W - abs(r["y"]))
                        near_ball = math.hypot(ball[0] - r["x"], ball[1] - r["y"]) if ball else 1e9
                        what = "robot<125mm" if near_robot < 125 else ("wall<60mm" if wall < 60 else ("ball<80mm" if near_ball < 80 else "free"))
                        stuck_near[what] += 1
                    if mode == "restart" and ball:
                        C["restart_still_ball_own_half"] += ball[0] < 0
                        C["restart_still"] += 1
                    tgt = th.get("target")
                    if tgt:
                        target_dist_still.append(math.hypot(tgt[0] - r["x"], tgt[1] - r["y"]))
    n = C["field_frames"] or 1
    print(f"files {len(paths)}; frames in GAME_ON {C['frames_game_on']}, not {C['frames_not_game_on']}")
    print(f"field-robot frames in play {C['field_frames']}, standing (<50 mm/s over 0.1 s) {C['field_still']} = {100*C['field_still']/n:.1f} %")
    print("referee commands:", dict(ref_counter))
    print("\n(position, mode): share of standing frames | share of that mode's frames standing")
    s = C["field_still"] or 1
    for k, c in modes_still.most_common(15):
        print(f"  {k}: {100*c/s:5.1f} % of standing | {100*c/modes_all[k]:5.1f} % of its {modes_all[k]} frames")
    print("\ncommand sent while standing:")
    for k, c in cmd_class.most_common():
        print(f"  {k}: {100*c/s:.1f} %")
    print("driving but not moving, what is near:", dict(stuck_near))
    if C["restart_still"]:
        print(f"standing in the set play: ball in our half {100*C['restart_still_ball_own_half']/C['restart_still']:.1f} % of those frames")
    if target_dist_still:
        t = sorted(target_dist_still)
        q = lambda p: t[int(p * (len(t) - 1))]
        print(f"\ndistance to own target while standing: median {q(.5):.0f} mm, p25 {q(.25):.0f}, p75 {q(.75):.0f}, share <50 mm {100*sum(x<50 for x in t)/len(t):.1f} %")
    te = sorted(x for x in track_err if x == x)
    if te:
        print(f"tracker vs simulator, our robots: median {te[len(te)//2]:.1f} mm, p99 {te[int(.99*(len(te)-1))]:.1f} mm, max {te[-1]:.1f} mm")

if __name__ == "__main__":
    main(sys.argv[1:])
