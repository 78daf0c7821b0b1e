# params layer
