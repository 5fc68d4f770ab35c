"""Steps per second from Python: ares.World.step with constant commands (bench/python/long-run.toml),
and Gymnasium's CartPole-v1 (unwrapped) stepped the same way; median of 5 runs of 200,000
steps each. Run from the repository's root; compare with `ares simulate bench/python/long-run.toml`.
"""
import statistics, time
import numpy as np
import gymnasium
import ares

def ares_world(n):
    w = ares.World("bench/python/long-run.toml")
    cmd = np.array([0.5, 0.3])
    t = time.perf_counter()
    for _ in range(n):
        w.step(cmd)
    dt = time.perf_counter() - t
    return n / dt, w.pose

def cartpole(n):
    env = gymnasium.make("CartPole-v1").unwrapped
    env.reset(seed=0)
    t = time.perf_counter()
    for i in range(n):
        _, _, term, _, _ = env.step(i % 2)
        if term:
            env.reset()
    return n / (time.perf_counter() - t)

n = 200_000
a = [ares_world(n) for _ in range(5)]
c = [cartpole(n) for _ in range(5)]
print("ares.World.step steps/s median", f"{statistics.median(x for x, _ in a):.3e}", "final pose", a[0][1])
print("CartPole-v1 (unwrapped) steps/s median", f"{statistics.median(c):.3e}")
