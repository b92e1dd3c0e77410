"""Read recorded episodes: CSV, Parquet and ROS bags of force/torque messages.

Every reader returns an *episode* (see ``docs/data_model.md``): a
:class:`pandas.DataFrame` whose
index is the time in seconds (float, strictly increasing, named ``time``) and
whose columns are channels, validated by the same checks as every estimator
input; errors name the file.

- :func:`read_csv`, :func:`read_parquet`: episode files with a time column;
- :func:`read_rosbag`: ``geometry_msgs/msg/WrenchStamped`` messages of a ROS1
  (``.bag``) or ROS2 (bag folder, ``.db3`` or ``.mcap``) bag, through the
  optional `rosbags <https://pypi.org/project/rosbags/>`_ package
  (``pip install skshapelet[ros]``); :func:`iter_rosbag` yields the same
  samples in chunks, for replay;
- :func:`read_episode`: any of these by the file's suffix; :func:`read_episodes`:
  a folder (or list) of episode files and a labels CSV (:func:`read_labels`);
- :func:`write_detections`: detected events as CSV or JSON (times rounded by
  :func:`clean_time`);
- :func:`cut_episodes`: cut long recordings into episodes from a windows table
  and carry their labels;
- :func:`from_aeon`, :func:`to_aeon`, :func:`from_sktime`, :func:`to_sktime`:
  converters from and to aeon/sktime collections (channels-first 3-D arrays,
  lists of 2-D arrays, MultiIndex DataFrames);
- :func:`save_model`, :func:`load_model`: model files, ``.skshapelet`` (safe
  to load, skshapelet's own format), ``.skops`` (safe, needs skops)
  or joblib (a pickle: loading it runs any code it contains, so
  :func:`load_model` needs ``trust_pickle=True`` for it).

The readers live by concern in private modules: ``_files`` (CSV, Parquet, the
time checks, :func:`clean_time`), ``_rosbag``, ``_folders`` (names, the reader by
suffix, reading and writing folders), ``_labels`` (labels and event-time
tables, detections), ``_cut`` (cutting recordings) and ``_convert`` (aeon and
sktime); this module is their one public namespace.
"""

from ..core._data import event_timestamps
from ..core._persistence import load_model, save_model
from ._convert import from_aeon, from_sktime, to_aeon, to_sktime
from ._cut import cut_episodes
from ._files import TIME_DECIMALS, TIME_UNITS, clean_time, read_csv, read_parquet
from ._folders import (
    EPISODE_SUFFIXES,
    episode_name,
    find_episodes,
    read_episode,
    read_episodes,
    write_episodes,
)
from ._labels import (
    DETECTION_COLUMNS,
    read_event_times,
    read_labels,
    with_event_times,
    write_detections,
)
from ._rosbag import WRENCH_TYPES, iter_rosbag, read_rosbag, rosbag_topics

__all__ = ["read_csv", "read_parquet", "read_rosbag", "iter_rosbag",
           "rosbag_topics", "read_episode", "read_episodes", "find_episodes",
           "episode_name", "read_labels", "read_event_times", "with_event_times",
           "write_detections", "from_aeon",
           "to_aeon", "from_sktime", "to_sktime", "save_model", "load_model",
           "event_timestamps", "clean_time", "cut_episodes", "write_episodes",
           "WRENCH_TYPES", "TIME_DECIMALS",
           "EPISODE_SUFFIXES", "DETECTION_COLUMNS", "TIME_UNITS"]
