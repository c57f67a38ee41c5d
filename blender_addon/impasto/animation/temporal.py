"""Temporal keys of stroke layers (thesis §4.5): a layer's opacity and positions keyed to
frames of the timeline, bounded by sentinel keys, overriding the configuration-space keys
where they apply (evaluated in configuration.slot_weights through `_impasto.TemporalTrack`).

A temporal key shows the values of one of the layer's keys (Object.impasto.configuration_keys,
its "value slot"); keys made for the timeline alone have no configuration point
(in_configuration_space off), so the configuration-space interpolation ignores them.
"""
from . import configuration


def add_temporal_key(layer, frame, slot=None, opacity=None, positions=None, sentinel=False,
                     name=None):
    """Adds a temporal key at `frame`: a sentinel, or a key showing layer key `slot`, or
    (slot None) a new timeline-only value with the given opacity and/or positions ((P,3)
    rest-pose local, read_strokes order). Returns the temporal key. ValueError on another
    temporal key at the same frame, a slot that does not exist, or no value."""
    temporal = layer.impasto.temporal_keys
    for other in temporal:
        if abs(other.frame - frame) < 1e-9:
            raise ValueError(f"layer '{layer.name}' already has a temporal key at frame {frame:g}")
    keys = layer.impasto.configuration_keys
    if not sentinel:
        if slot is None:
            if opacity is None and positions is None:
                raise ValueError("a temporal key needs an opacity and/or positions, or a slot")
            value = keys.add()
            value.name = name or f"Frame {frame:g}"
            value.in_configuration_space = False
            value.use_opacity = opacity is not None
            try:
                configuration.write_key_values(layer, value, opacity, positions)
            except ValueError:
                keys.remove(len(keys) - 1)
                raise
            slot = len(keys) - 1
        elif not 0 <= slot < len(keys):
            raise ValueError(f"layer '{layer.name}' has no key {slot} to show on the timeline")
    key = temporal.add()
    key.name = "Sentinel" if sentinel else (name or keys[slot].name)
    key.frame = frame
    key.is_sentinel = sentinel
    key.slot = 0 if sentinel else slot
    layer.impasto.active_temporal_key_index = len(temporal) - 1
    configuration.tag_changed(layer)
    return key


def remove_temporal_key(layer, index):
    """Removes temporal key `index`, and its value when no other key uses it and it has no
    configuration point."""
    temporal = layer.impasto.temporal_keys
    if not 0 <= index < len(temporal):
        raise ValueError(f"layer '{layer.name}' has no temporal key {index}")
    key = temporal[index]
    slot, sentinel = key.slot, key.is_sentinel
    temporal.remove(index)
    layer.impasto.active_temporal_key_index = max(0, min(index, len(temporal) - 1))
    keys = layer.impasto.configuration_keys
    if not sentinel and slot < len(keys) and not keys[slot].in_configuration_space and \
            not any(not other.is_sentinel and other.slot == slot for other in temporal):
        configuration.remove_key(layer, slot)
    configuration.tag_changed(layer)
