"""A random agent in ares's Gymnasium environment: episodes of one experiment's trials.

    python3 python/examples/gym_random_agent.py --episodes 5
"""

import argparse

import ares.gym


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--experiment", default="experiments/obstacle-avoidance.toml")
    p.add_argument("--episodes", type=int, default=5)
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args(argv)

    env = ares.gym.make(a.experiment)
    env.action_space.seed(a.seed)
    obs, info = env.reset(seed=a.seed)
    returns = []
    for episode in range(a.episodes):
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            total += reward
            done = terminated or truncated
        returns.append(total)
        print(f"episode {episode} (trial {episode} of seed {a.seed}): steps {info['steps']} "
              f"return {total:.6f} fitness {info['fitness']:.6f} collided {info['collided']}")
        obs, info = env.reset()
    env.close()
    return returns


if __name__ == "__main__":
    main()
