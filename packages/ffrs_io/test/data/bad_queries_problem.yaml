map: small_map.yaml
queries: bad_queries.csv
