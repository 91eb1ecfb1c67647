"""A layered drawing of a small directed graph (the LTS page's layout).

States go in layers by their breadth-first distance from the initial state (states
not reached from it last); within a layer they are ordered by the mean position of
their neighbours in the layer above and below, a few sweeps each way (the barycentre
heuristic of Sugiyama-style drawings), which keeps most transitions short and few of
them crossing.  Deterministic: the same graph gives the same picture.

Examples
--------
>>> pos, width, height = layered(4, 0, [(0, 1), (0, 2), (1, 3), (2, 3)])
>>> [y for _, y in pos], width, height
([0, 90, 90, 180], 110, 180)
"""

from __future__ import annotations

from collections import deque

__all__ = ["DX", "DY", "layered"]

DX = 110  # px between neighbours in a layer
DY = 90   # px between layers
SWEEPS = 4


def layered(n: int, initial: int, edges: list[tuple[int, int]]
            ) -> tuple[list[tuple[int, int]], int, int]:
    """Positions ``(x, y)`` of states ``0..n-1``, and the drawing's width and height."""
    succ: list[list[int]] = [[] for _ in range(n)]
    pred: list[list[int]] = [[] for _ in range(n)]
    for s, d in edges:
        if s != d:
            succ[s].append(d)
            pred[d].append(s)
    depth = [-1] * n
    order: list[int] = []
    if n:
        depth[initial] = 0
        queue = deque([initial])
        while queue:
            s = queue.popleft()
            order.append(s)
            for d in succ[s]:
                if depth[d] < 0:
                    depth[d] = depth[s] + 1
                    queue.append(d)
    last = max(depth, default=0) + 1
    for s in range(n):
        if depth[s] < 0:
            depth[s] = last
            order.append(s)
    layers: dict[int, list[int]] = {}
    for s in order:
        layers.setdefault(depth[s], []).append(s)
    rank = {s: i for layer in layers.values() for i, s in enumerate(layer)}

    def centre(s: int, neighbours: list[list[int]]) -> float:
        near = [rank[t] for t in neighbours[s] if depth[t] != depth[s]]
        return sum(near) / len(near) if near else float(rank[s])

    def sweep(keys: list[int], neighbours: list[list[int]]) -> None:
        for d in keys:
            layer = layers[d]
            layer.sort(key=lambda s: (centre(s, neighbours), rank[s]))
            for i, s in enumerate(layer):
                rank[s] = i

    keys = sorted(layers)
    for _ in range(SWEEPS):
        sweep(keys[1:], pred)
        sweep(list(reversed(keys[:-1])), succ)
    widest = max((len(v) for v in layers.values()), default=1)
    pos = [(0, 0)] * n
    for d, layer in layers.items():
        shift = (widest - len(layer)) * DX // 2
        for i, s in enumerate(layer):
            pos[s] = (shift + i * DX, d * DY)
    width = (widest - 1) * DX
    height = (max(layers, default=0)) * DY
    return pos, width, height
