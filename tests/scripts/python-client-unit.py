#!/usr/bin/python3
"""shoal_client's pieces without a server: merge patches, the typed errors, the event stream's
parser and the history's reshaping into numpy arrays."""
import io
import sys
import unittest

import numpy as np

from shoal_client import errors
from shoal_client.events import EventStream
from shoal_client.history import History
from shoal_client.merge_patch import apply_merge_patch, merge_patch_between


class MergePatch(unittest.TestCase):
    def test_the_patch_between_two_missions_turns_one_into_the_other(self):
        before = {"controller": {"kappa1": 0.1, "kappa2": 0.3}, "name": "a", "gone": 1,
                  "links": [1, 2]}
        after = {"controller": {"kappa1": 0.2, "kappa2": 0.3}, "name": "a", "links": [1, 2, 3],
                 "new": {"x": 1}}
        patch = merge_patch_between(before, after)
        self.assertEqual(patch, {"controller": {"kappa1": 0.2}, "gone": None,
                                 "links": [1, 2, 3], "new": {"x": 1}})
        self.assertEqual(apply_merge_patch(before, patch), after)
        self.assertEqual(merge_patch_between(after, after), {})

    def test_a_number_that_changes_type_is_sent(self):
        self.assertEqual(merge_patch_between({"a": 1}, {"a": 1.0}), {"a": 1.0})


class Errors(unittest.TestCase):
    def test_each_refusal_kind_has_its_class(self):
        for kind, cls in (("stale_revision", errors.StaleRevision),
                          ("invalid_body", errors.InvalidBody),
                          ("read_only", errors.ReadOnly),
                          ("invalid_mission", errors.InvalidMission),
                          ("too_many_long_polls", errors.TooManyLongPolls),
                          ("forbidden_origin", errors.Forbidden)):
            e = errors.error_from_body(409, {"error": {"code": 409, "type": kind,
                                                       "message": "m", "path": "a.b"}})
            self.assertIsInstance(e, cls, kind)
            self.assertEqual((e.type, e.path, e.code), (kind, "a.b", 409))

    def test_an_unknown_kind_or_body_is_a_plain_shoal_error(self):
        e = errors.error_from_body(418, {"error": {"type": "teapot", "message": "m"}})
        self.assertIs(type(e), errors.ShoalError)
        self.assertEqual(e.type, "teapot")
        self.assertIs(type(errors.error_from_body(502, None)), errors.ShoalError)


class Events(unittest.TestCase):
    def test_state_and_trigger_events_are_parsed(self):
        text = (b": keep-alive\n\nid: 341\nevent: trigger\n"
                b"data: {\"follower\":2,\"name\":\"AUV2\",\"seq\":341,\"t\":170.5}\n\n"
                b"event: state\ndata: {\"t\": 1.5}\n\n")
        got = list(EventStream(io.BytesIO(text)))
        self.assertEqual([(e.event, e.id) for e in got], [("trigger", "341"), ("state", None)])
        self.assertEqual(got[0].data["follower"], 2)
        self.assertEqual(got[1].data, {"t": 1.5})


class Histories(unittest.TestCase):
    def test_rows_split_by_shapes_into_sample_follower_component(self):
        answer = {"series": ["formation_error", "events", "leader"],
                  "columns": ["t"] + [f"AUV{i}_{c}" for i in (1, 2) for c in "xyzab"]
                  + ["AUV1", "AUV2"] + [f"leader_{c}" for c in "xyzab"],
                  "vehicles": ["AUV1", "AUV2"],
                  "shapes": {"formation_error": [2, 5], "events": [2, 1], "leader": [5]},
                  "rows": [[0.5] + list(range(10)) + [1, 0] + [9, 8, 7, 6, None],
                           [1.0] + list(range(10, 20)) + [0, 1] + [1, 2, 3, 4, 5]]}
        h = History(answer)
        np.testing.assert_array_equal(h.t, [0.5, 1.0])
        self.assertEqual(h["formation_error"].shape, (2, 2, 5))
        self.assertEqual(h["formation_error"][1, 1, 0], 15)  # AUV2_x of the second sample
        self.assertEqual(h["events"][:, :, 0].tolist(), [[1, 0], [0, 1]])
        self.assertEqual(h["leader"].shape, (2, 5))
        self.assertTrue(np.isnan(h["leader"][0, 4]))

    def test_shapes_that_do_not_cover_the_columns_are_refused(self):
        with self.assertRaises(ValueError):
            History({"series": ["leader"], "columns": ["t", "a", "b"], "vehicles": [],
                     "shapes": {"leader": [5]}, "rows": []})


if __name__ == "__main__":
    result = unittest.main(exit=False, verbosity=1).result
    sys.exit(0 if result.wasSuccessful() and result.testsRun > 0 else 1)
