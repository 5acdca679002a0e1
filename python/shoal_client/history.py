"""GET /api/v1/history as numpy arrays, laid out by the answer's own `shapes`."""

import numpy as np


class History:
    """h.t: the sample times; h[name]: that series as [sample, follower, component] (per
    follower) or [sample, component] (the leader's); h.vehicles: the followers' names;
    h.series: the names, in the order asked."""

    def __init__(self, answer):
        self.series = list(answer["series"])
        self.columns = list(answer["columns"])
        self.vehicles = list(answer["vehicles"])
        rows = answer["rows"]
        # null (a non-finite value) becomes NaN.
        table = np.array([[np.nan if x is None else x for x in row] for row in rows],
                         dtype=float).reshape(len(rows), len(self.columns))
        self.t = table[:, 0].copy()
        self._arrays = {}
        at = 1
        for name in self.series:
            shape = tuple(answer["shapes"][name])
            width = int(np.prod(shape))
            self._arrays[name] = table[:, at:at + width].reshape((len(rows),) + shape).copy()
            at += width
        if at != len(self.columns):
            raise ValueError(f"the shapes cover {at} of {len(self.columns)} columns")

    def __getitem__(self, name):
        return self._arrays[name]

    def __contains__(self, name):
        return name in self._arrays

    def __len__(self):
        return len(self.t)

    def keys(self):
        return self._arrays.keys()
