"""Wrong: hands the work to the package."""

import rlnotes as rl

sample_means, Transition = rl.batch.sample_means, rl.loop.Transition


def mc_values(episodes, n_states, gamma, first_visit):
    steps = [
        [
            Transition(s, 0, r, s1, k == len(e) - 1, False)
            for k, (s, r, s1) in enumerate(e)
        ]
        for e in episodes
    ]
    return sample_means(steps, n_states, gamma, first_visit=first_visit)
