"""Reading and writing the versioned YAML model files (docs/MODEL_FORMATS.md): one place for the safe loading,
the format/version check and the atomic write that detectors.yaml and classifier.yaml share."""
import os
from typing import Dict

import yaml
from gesture_learning import yaml_text


def read_versioned(path: str, fmt: str, version: int = 1) -> Dict:
    """safe_load of `path`; ValueError naming the file and field unless it is `fmt`, version `version`."""
    try:
        with open(path, 'rb') as f:
            doc = yaml_text.load(f.read().decode('utf-8'))
    except OSError as e:
        raise ValueError(f'{path}: cannot open: {e.strerror}') from None
    except UnicodeDecodeError as e:
        raise ValueError(f'{path}: not UTF-8 text (byte {e.start})') from None
    except yaml.YAMLError as e:
        raise ValueError(f'{path}: not valid YAML: {e}') from None
    except RecursionError:   # PyYAML composes nested nodes by recursion
        raise ValueError(f'{path}: nested too deeply to be a model file') from None
    if not isinstance(doc, dict) or doc.get('format') != fmt:
        raise ValueError(f"{path}: field 'format' is not '{fmt}'")
    if doc.get('version') != version:
        raise ValueError(f"{path}: field 'version' is {doc.get('version')!r}, this reader knows version {version}")
    return doc


def write_atomically(path: str, text: str) -> None:
    """Writes through a temporary file and a rename, so a reader never sees half a model."""
    tmp = path + '.tmp'
    with open(tmp, 'w') as f:
        f.write(text)
    os.replace(tmp, path)
