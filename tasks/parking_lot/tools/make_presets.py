#!/usr/bin/env python3
"""Writes the preset lots in assets/parking_lot/ (run from the repository root). The files are
checked in; this script documents how they were laid out and regenerates them."""
import json, math, os

PI2 = math.pi / 2


def car(x, y, heading):
    return {"kind": "car", "box": {"center": [x, y], "heading": heading, "length": 4.8, "width": 2.0}}


def row(y, x0, x1, pitch, free, heading=PI2):
    """Parked cars centred on y from x0 to x1 every `pitch` metres, leaving the listed spot indices free."""
    out, spots, i, x = [], [], 0, x0
    while x <= x1 + 1e-9:
        if i in free:
            spots.append((i, round(x, 3)))
        else:
            out.append(car(round(x, 3), y, heading))
        i += 1
        x += pitch
    return out, spots


def lot(name, description, boundary, obstacles, lanes, start, goals):
    return {"format": "apprentice.parking_lot", "version": 1, "task": "parking_lot", "name": name,
            "description": description,
            "lot": {"boundary": boundary, "car": {"length": 4.5, "width": 1.9, "min_turn_radius": 4.0},
                    "start": start, "goals": goals, "lanes": lanes, "obstacles": obstacles}}


def lane(a, b, width=7.0, two_way=False):
    return {"from": a, "to": b, "width": width, "two_way": two_way}


def training():
    south, _ = row(2.5, 5.0, 35.0, 2.8, free={3})
    north, spots = row(27.5, 5.0, 35.0, 2.8, free={6})
    island = {"kind": "island", "box": {"center": [20.0, 15.0], "heading": 0.0, "length": 22.0, "width": 4.0}}
    lanes = [lane([2.0, 9.0], [38.0, 9.0]), lane([36.5, 6.0], [36.5, 24.0]),
             lane([38.0, 21.0], [2.0, 21.0]), lane([3.5, 24.0], [3.5, 6.0])]
    (_, gx), = spots
    sx = 5.0 + 2.8 * 3
    return lot("training", "40 x 30 m: two rows of parked cars, a central island, a one-way loop "
               "(east along the south aisle, north, west along the north aisle, south); two goals: a "
               "free spot in the north row and one in the south row behind the start, both nose in.",
               [[0, 0], [40, 0], [40, 30], [0, 30]], south + north + [island], lanes,
               [22.0, 9.0, 0.0], [{"name": "north-6", "pose": [gx, 27.4, PI2]},
                                  {"name": "south-3", "pose": [round(sx, 3), 2.6, -PI2]}])


def training_2():
    # a second training lot for Maximum Margin Planning: wider, a 3 m pitch, a hexagonal island, a
    # spot ahead-left across the island and one behind the start
    south, south_spots = row(2.5, 5.0, 41.0, 3.0, free={5})
    north, north_spots = row(27.5, 5.0, 41.0, 3.0, free={3})
    island = {"kind": "island", "polygon": [[9, 15], [11, 13], [35, 13], [37, 15], [35, 17], [11, 17]]}
    lanes = [lane([2.0, 9.0], [44.0, 9.0]), lane([42.0, 6.0], [42.0, 24.0]),
             lane([44.0, 21.0], [2.0, 21.0]), lane([4.0, 24.0], [4.0, 6.0])]
    (_, nx), = north_spots
    (_, sx), = south_spots
    return lot("training-2", "46 x 30 m: two rows of parked cars at a 3 m pitch, a hexagonal island, a "
               "one-way loop like the training lot's; two goals: a spot in the north row across the "
               "island and one in the south row 11 m behind the start, both nose in.",
               [[0, 0], [46, 0], [46, 30], [0, 30]], south + north + [island], lanes,
               [31.0, 9.0, 0.0], [{"name": "north-3", "pose": [nx, 27.4, PI2]},
                                  {"name": "south-5", "pose": [sx, 2.6, -PI2]}])


def test_behind():
    south, spots = row(2.5, 5.0, 35.0, 2.8, free={2})
    north, _ = row(27.5, 5.0, 35.0, 2.8, free=set())
    island = {"kind": "island", "polygon": [[9, 13], [31, 13], [31, 17], [9, 17], [7, 15]]}
    lanes = [lane([2.0, 9.0], [38.0, 9.0]), lane([36.5, 6.0], [36.5, 24.0]),
             lane([38.0, 21.0], [2.0, 21.0]), lane([3.5, 24.0], [3.5, 6.0])]
    (_, gx), = spots
    return lot("test-behind", "40 x 30 m like the training lot, but the free spot is in the south row "
               "behind the start: driving forward means a lap of the loop; reversing is short.",
               [[0, 0], [40, 0], [40, 30], [0, 30]], south + north + [island], lanes,
               [18.0, 9.0, 0.0], [{"name": "south-2", "pose": [gx, 2.6, -PI2]}])


def test_aisle():
    south, _ = row(2.5, 6.0, 44.0, 2.8, free=set())
    north, spots = row(19.5, 6.0, 44.0, 2.8, free={9})
    curb = {"kind": "curb", "polygon": [[46, 9], [50, 6], [50, 16]]}
    lanes = [lane([2.0, 11.0], [46.0, 11.0], width=12.0, two_way=True)]
    (_, gx), = spots
    return lot("test-aisle", "50 x 22 m: one two-way aisle between two rows, a triangular curb at "
               "the east end; the goal is a free spot in the north row, nose in.",
               [[0, 0], [50, 0], [50, 22], [0, 22]], south + north + [curb], lanes,
               [4.0, 10.0, 0.0], [{"name": "north-9", "pose": [gx, 19.4, PI2]}])


def test_angled():
    # a rotated lot: principal directions 30° / 120°
    a = math.radians(30)
    c, s = math.cos(a), math.sin(a)
    rot = lambda x, y: [round(20 + c * x - s * y, 4), round(5 + s * x + c * y, 4)]
    boundary = [rot(0, 0), rot(36, 0), rot(36, 24), rot(0, 24)]
    obstacles = []
    for i in range(11):
        x = 5 + 2.8 * i
        if i != 7:
            p = rot(x, 21.5)
            obstacles.append(car(p[0], p[1], round(a + PI2, 6)))
        p = rot(x, 2.5)
        obstacles.append(car(p[0], p[1], round(a + PI2, 6)))
    gx = 5 + 2.8 * 7
    lanes = [lane(rot(2, 12), rot(34, 12), width=14.0)]
    start = rot(4, 12) + [round(a, 6)]
    goal = rot(gx, 21.4) + [round(a + PI2, 6)]
    return lot("test-angled", "a 36 x 24 m lot rotated by 30 degrees: one one-way aisle between two "
               "rows; the goal is a free spot in the far row.", boundary, obstacles, lanes, start,
               [{"name": "far-7", "pose": goal}])


if __name__ == "__main__":
    out = "assets/parking_lot"
    os.makedirs(out, exist_ok=True)
    for doc in (training(), training_2(), test_behind(), test_aisle(), test_angled()):
        with open(os.path.join(out, doc["name"] + ".json"), "w") as f:
            json.dump(doc, f, indent=2)
            f.write("\n")
