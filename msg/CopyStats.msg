# How an image hop between two nodelets behaved: the zero-copy proof.
Header header
string topic               # the image topic that was checked
uint32 received            # images received so far
uint32 zero_copy           # of those, delivered as the very object the producer published
uint32 copies              # of those, delivered as a copy (serialised, or buffer copied by the consumer)
uint32 unknown             # not registered by any producer in this process (e.g. from another process)
