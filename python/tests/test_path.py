# render(integrator=..., max_bounces=...): path tracing through Python, direct light as an
# option, and bad values refused at their keyword argument.
import numpy as np
import pytest

import covariant
from conftest import arrays_scene


def test_bounces_only_add_light_and_zero_is_direct():
    scene = arrays_scene()
    direct = covariant.render(scene, spp=4, resolution=(24, 16), integrator="direct")
    zero = covariant.render(scene, spp=4, resolution=(24, 16), max_bounces=0)
    path = covariant.render(scene, spp=4, resolution=(24, 16))  # path, 12 bounces, by default
    assert np.array_equal(zero["color"], direct["color"])
    assert (path["color"] >= direct["color"]).all()
    assert (path["color"] > direct["color"]).any()


@pytest.mark.parametrize("kwargs, location", [
    ({"integrator": "photon"}, "integrator"),
    ({"max_bounces": -1}, "max_bounces"),
    ({"max_bounces": 1025}, "max_bounces"),
])
def test_bad_values_name_their_argument(kwargs, location):
    with pytest.raises(covariant.InputError) as caught:
        covariant.render(arrays_scene(), spp=1, resolution=(8, 8), **kwargs)
    assert caught.value.location == location, str(caught.value)
