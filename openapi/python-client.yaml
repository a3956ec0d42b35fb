# openapi-python-client configuration for openapi/openapi.json (README, "Client").
#
# The generator types JSON bodies and answers, text/* answers and application/octet-stream
# bodies and answers; it drops what it cannot type. These overrides give it the three media
# types of the spec that it has no type for, without changing what is sent or received:
#   text/csv       request bodies (POST /v1/schedule and the plot routes): a File
#   image/png      answers of the plot routes: bytes (the client's Response.content)
#   image/svg+xml  answers of the plot routes: text
# The request's Content-Type stays the spec's own (text/csv).
content_type_overrides:
  text/csv: application/octet-stream
  image/png: application/octet-stream
  image/svg+xml: text/plain
