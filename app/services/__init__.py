"""One module per route family: request model -> library call -> encoded answer.

The functions are synchronous; the routes run them in the thread pool so the event loop
stays free. What the families share (the robot and the trajectory of a request, the sample
limit, JSON encoding, giving memory back) is in :mod:`.common`.
"""
